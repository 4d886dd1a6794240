#pragma once
// The study's report, rendered from its plan and measurements alone: every statement of the paper with the
// values measured for it, their uncertainties, which modes were detected, the rule applied and the verdict
// (report.json), and the same as markdown (report.md) with the per-run table and the steady states'
// provenance. No number in the text is typed by hand: each comes from the plan or the survey.

#include <filesystem>
#include <string>
#include <vector>

#include "study/plan.hpp"
#include "study/study.hpp"

namespace booming::study {

struct Statement {
  std::string id;        // short key, e.g. "f_kn"
  std::string paper;     // what the paper says (its numbers as it states them)
  std::string measured;  // what we measured, in words with numbers
  std::string rule;      // the rule the verdict applies
  Verdict verdict = Verdict::NotRun;
  std::vector<std::pair<std::string, double>> values;  // the numbers behind it (NaN: not measured)
  std::vector<std::string> points;                     // the study points it rests on
};

struct Report {
  std::string planName;
  std::vector<Statement> statements;
  std::vector<Statement> beyond;      // beyond the paper: Hertz contacts and a soft surface layer simulated
  std::vector<Statement> arithmetic;  // the paper's calculations checked (formulas, no verdict on measurement)
  std::vector<std::string> figures;   // the figures drawn beside the report (file names), shown in its markdown
  std::string markdown;
  std::string json;
};

// `diameter` (m) for the physical Hz; `figures`: the figures' file names beside report.md (writeFigures()).
Report makeReport(const Plan& plan, const Survey& survey, double diameter, const std::vector<std::string>& figures = {});
// The closing answer to the question "can the vibrations of a flowing sand bed be the sound of booming dunes?",
// in words that follow from the statements' verdicts and values alone (the `oscillation` statement's detections
// and steadiness per distance above repose, `rest`, `dunes`, `hertz_glass`).
std::string closingAnswer(const Report& report);
// Writes report.md and report.json into root (atomically).
void writeReport(const Report& report, const std::filesystem::path& root);

}  // namespace booming::study

#pragma once
// The study's figures (PNG, drawn offscreen with the ui module's plots): each repose search's trials over
// time, each flow's windows, the flows' and rests' frequencies against kn and depth, the amplitude against kn, and the beds at rest's mode
// shapes against the quarter wave. Detected modes are
// filled dots; peaks that failed the detection gate are hollow rings, never fitted.

#include <filesystem>
#include <vector>

#include "study/plan.hpp"
#include "study/study.hpp"

namespace booming::study {

// Writes the figures into root and returns their file names (for the report).
std::vector<std::filesystem::path> writeFigures(const Plan& plan, const Survey& survey, const std::filesystem::path& root);

}  // namespace booming::study

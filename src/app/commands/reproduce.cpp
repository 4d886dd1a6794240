// booming reproduce: the study of the paper's claims (src/study/): the full plan, its quick plan (one record of each
// steady state the full study shipped) or the smoke test's; resumable, derived again from its folders.

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <stdexcept>

#include "app/commands/commands.hpp"
#include "run/stop_request.hpp"
#include "study/figures.hpp"
#include "study/report.hpp"
#include "study/segment_runner.hpp"
#include "study/study.hpp"

#ifdef BOOMING_WITH_RENDER
#include "app/analysis_outputs.hpp"
#endif

namespace booming::app::commands {

namespace {

namespace fs = std::filesystem;

struct ReproduceOptions {
  bool quick = false;
  bool smoke = false;
  fs::path output;
  fs::path steadyStates;  // --quick: where the shipped steady states are ("": assets/reproduce/steady)
  fs::path ship;          // copy the study's settled flows at the stiffest kn here, with steady.json
  int jobs = 2;
  double diameter = 200e-6;  // m
  bool dryRun = false;
  bool reportOnly = false;
};

#ifdef BOOMING_WITH_RENDER
// The figures of the study and, beside each bed at rest whose mode was detected, its mode shape (the quarter wave).
// The study's figures beside the report (their names, for it), and each detected bed at rest's own plots in its
// record's folder while its series are there (a record brought back from the saved progress has only its analysis).
std::vector<std::string> drawFigures(const study::Plan& plan, const study::Survey& survey, const fs::path& root) {
  std::vector<std::string> names;
  for (const fs::path& f : study::writeFigures(plan, survey, root)) names.push_back(f.string());
  for (const auto& p : survey.points) {
    if (p.spec.kind != study::PointKind::Rest || !p.record || !study::detect(*p.record, plan.detection).detected) continue;
    analysis::AnalysisWindow ringing;
    ringing.afterStop = 2.0;
    const fs::path dir = p.recordFolder.empty() ? root / p.spec.name / "record" : p.recordFolder;
    if (!fs::exists(dir / "series.h5")) continue;
    try {
      writeAnalysisPlots(dir, analysis::analyseBed(dir, ringing));
    } catch (const std::runtime_error&) {
      writeAnalysisPlots(dir, analysis::analyseBed(dir));  // it never came to rest: the whole record, as judged
    }
  }
  return names;
}
#endif

int reproduce(const ReproduceOptions& o) {
  if (study::serveSegmentsIfWorker()) return 0;  // an MPI rank other than 0: it ran what rank 0 sent
  if (o.quick && o.smoke) throw std::invalid_argument("reproduce: --quick and --smoke are two plans: choose one");
  if (!o.steadyStates.empty() && !o.quick) throw std::invalid_argument("reproduce: --steady-states is the quick plan's: add --quick");
  const study::Plan plan = o.quick   ? study::quickPlan(o.steadyStates.empty() ? study::shippedSteadyFolder() : o.steadyStates)
                           : o.smoke ? study::smokePlan()
                                     : study::fullPlan();
  const fs::path root = !o.output.empty() ? o.output : o.quick ? "recordings/reproduce-quick" : "recordings/reproduce";
  if (!o.ship.empty()) {
    if (o.quick) throw std::invalid_argument("reproduce: --ship copies the full study's steady states: drop --quick");
    const int n = study::shipSteadyStates(plan, study::survey(plan, root), o.ship);
    fmt::print("shipped {} steady state(s) of {} into {} (steady.json)\n", n, root.string(), o.ship.string());
    return 0;
  }
  const std::string again = fmt::format("booming reproduce{} -o {}", o.quick ? " --quick" : o.smoke ? " --smoke" : "", root.string());
  study::StudyOptions options;
  options.jobs = o.jobs;
  // The quick plan's few records share the cores (the engine's results do not depend on its threads).
  if (o.quick) options.threads = std::max(1, o.jobs / static_cast<int>(plan.shipped.size()));
  options.dryRun = o.dryRun;
  study::Survey survey;
  try {
    survey = o.reportOnly ? study::survey(plan, root) : study::runStudy(plan, root, options);
  } catch (const study::SegmentRunner::Stopped& stop) {
    // What was done so far is reported; the study goes on with the same command.
    study::writeReport(study::makeReport(plan, study::survey(plan, root), o.diameter), root);
    fmt::print(stderr, "reproduce: {}; the report so far is in {}; resume with: {}\n", stop.what(), (root / "report.md").string(), again);
    return run::stopExitCode(stop.signal);
  }
  if (o.dryRun) return 0;
  std::vector<std::string> figures;
#ifdef BOOMING_WITH_RENDER
  figures = drawFigures(plan, survey, root);
#endif
  study::writeReport(study::makeReport(plan, survey, o.diameter, figures), root);
  fmt::print("wrote {} and report.json\n", (root / "report.md").string());
  return 0;
}

}  // namespace

Command addReproduce(CLI::App& cli) {
  auto o = std::make_shared<ReproduceOptions>();
  auto* cmd = cli.add_subcommand("reproduce", "The paper's study beside its statements: report.md, report.json and figures "
                                              "(resumable: the same command goes on where it stopped)");
  cmd->add_flag("--quick", o->quick,
                "One record of each steady state the full study shipped (assets/reproduce/steady): the flows at the paper's "
                "stiffness; its report says which claims a quick run cannot settle");
  cmd->add_option("--steady-states", o->steadyStates, "--quick: the shipped steady states' folder (its steady.json)");
  cmd->add_flag("--smoke", o->smoke,
                "The study's machinery on beds of a few hundred grains in about a minute (a check, not the paper)");
  cmd->add_option("-o,--output", o->output,
                  "The study's folder (default recordings/reproduce; --quick: recordings/reproduce-quick)");
  cmd->add_option("--ship", o->ship,
                  "Copy the settled flows at the stiffest kn of the study in -o (the states their records start from) into "
                  "this folder with steady.json, for --quick; run nothing");
  cmd->add_option("--jobs", o->jobs, "Segments at once, each in its own process with one engine thread")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_option("--diameter", o->diameter, "Grain diameter d for the Hz, m")->capture_default_str();
  cmd->add_flag("--dry-run", o->dryRun, "Print what the study has done and runs next; run nothing");
  cmd->add_flag("--report-only", o->reportOnly,
                "Write the study's report and figures from what it has done so far; run nothing");
  return {cmd, [o](const Globals&) { return reproduce(*o); }};
}

}  // namespace booming::app::commands

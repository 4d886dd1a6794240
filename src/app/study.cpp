#include "app/study.hpp"

#include <fmt/format.h>

#include "app/analysis_outputs.hpp"
#include "run/progress.hpp"
#include "io/text_file.hpp"
#include "run/runner.hpp"

namespace booming::app {

namespace fs = std::filesystem;

std::string runAndAnalyse(const scene::Scene& scene, const fs::path& dir, const analysis::AnalysisWindow& window,
                          bool force, const std::string& label) {
  const bool done = fs::exists(dir / "summary.json") && fs::exists(dir / "analysis.json");
  if (done && !force) {
    fmt::print("{} is done (summary.json, analysis.json): skipped\n", label);
    return "";
  }
  run::StageProgress progress;
  if (!force && fs::exists(dir / "summary.json")) {
    fmt::print("{} has run (summary.json): analysing it\n", label);
  } else if (!force && fs::exists(dir / "state.h5")) {
    fmt::print("{} resumes from its checkpoint\n", label);
    run::Runner::resume(dir, &progress, scene.threads)->run();
  } else {
    run::Runner runner(scene, dir, &progress);  // every parameter is checked before anything is written
    fs::create_directories(dir);
    for (const auto& f : run::outputFiles()) fs::remove(dir / f);
    fs::remove(dir / "analysis.json");
    runner.run();
  }
  try {
    const analysis::BedModeReport r = analysis::analyseBed(dir, window);
    io::writeTextAtomically(dir / "analysis.json", r.json());
    writeSpectrumFile(dir / "spectrum.h5", r);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace booming::app

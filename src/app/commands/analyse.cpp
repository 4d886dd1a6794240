// booming analyse: the bed's lowest mode from a run's series (analysis.json, spectrum.h5, PNG plots).

#include <fmt/core.h>

#include <filesystem>
#include <memory>

#include "app/analysis_outputs.hpp"
#include "app/commands/commands.hpp"
#include "io/text_file.hpp"

namespace booming::app::commands {

namespace fs = std::filesystem;

namespace {

struct AnalyseOptions {
  fs::path dir;
  analysis::AnalysisWindow window;
  bool force = false;
};

void printReport(const analysis::BedModeReport& r, const fs::path& out, const std::vector<fs::path>& plots) {
  if (!r.detected) {
    fmt::print("no mode detected over t = {:.2f} .. {:.2f} ({}): {}{}. The spectrum's highest peak, which is not a mode:\n",
               r.from, r.from + r.sampleInterval * static_cast<double>(r.samples - 1), r.windowRule, r.detection,
               r.stopTime < 0.0 ? "; the bed never came to rest" : fmt::format("; the bed moved until t = {:.2f}", r.stopTime));
  }
  fmt::print("{} over t = {:.2f} .. {:.2f}: f = {:.4f} sqrt(g/d) ({:.3f} x the chain model's {:.4f}; "
             "Welch bin {:.3f} of width {:.3f}), peak {:.1f} x background, bottom-top coherence {:.3f} (layers {} "
             "and {}); wrote {}\n",
             r.detected ? "lowest mode" : "highest peak", r.from, r.from + r.sampleInterval * static_cast<double>(r.samples - 1), r.refinedFrequency,
             r.refinedFrequency / r.chainFrequency, r.chainFrequency, r.peakFrequency, r.resolution, r.peakRatio,
             r.coherence, r.bottomLayer, r.topLayer, out.string());
  fmt::print("  amplitude {:.3g} sqrt(gd) (sinusoid fit; band r.m.s. {:.3g}), f = {:.4f} +- {:.4f}; kinetic energy at "
             "{:.4f} = {:.3f} f_v; mode shape {:.3f} r.m.s. off the quarter wave; also wrote spectrum.h5",
             r.amplitude, r.bandRms, r.refinedFrequency, r.frequencyUncertainty, r.keFrequency, r.keOverVz,
             r.modeShapeDeviation);
  for (const auto& p : plots) fmt::print(", {}", p.filename().string());
  fmt::print("\n");
}

int analyseRun(const AnalyseOptions& o) {
  const analysis::BedModeReport r = analyseWhereItRings(o.dir, o.window);
  const fs::path out = o.dir / "analysis.json";
  if (fs::exists(out) && !o.force) {
    throw UsageError(fmt::format("{} exists: pass --force to replace it", out.string()));
  }
  io::writeTextAtomically(out, r.json());
  writeSpectrumFile(o.dir / "spectrum.h5", r);
  printReport(r, out, writeAnalysisPlots(o.dir, r));
  return 0;
}

}  // namespace

Command addAnalyse(CLI::App& cli) {
  auto o = std::make_shared<AnalyseOptions>();
  auto* cmd = cli.add_subcommand("analyse", "The bed's lowest vertical mode from a run's series.h5: "
                                            "peak frequency, peak over background, bottom-top coherence");
  cmd->alias("analyze");
  cmd->add_option("dir", o->dir, "A run folder")->required();
  cmd->add_option("--from", o->window.from, "Analyse samples from this time on, sqrt(d/g)");
  cmd->add_option("--after-stop", o->window.afterStop,
                  "Analyse from this long after the flow stopped (|vx_bed| < 1e-2 for good), sqrt(d/g)");
  cmd->add_option("--length", o->window.length, "Length of the analysed window, sqrt(d/g)");
  cmd->add_flag("--force", o->force, "Replace an existing analysis.json");
  return {cmd, [o](const Globals&) { return analyseRun(*o); }};
}

}  // namespace booming::app::commands

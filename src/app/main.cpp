// booming: command-line front end. Subcommands:
//   run        a scene through the protocol (default: teaching-demo), outputs under recordings/<scene>/
//   scene      print a scene (or the defaults) as complete TOML, or list the shipped ones
//   analyse    the bed's lowest mode from a run's series (analysis.json, spectrum.h5, PNG plots)
//   sonify     a run's tone as audio at the physical scale of a grain diameter
//   hertz      the paper's Hertz estimate for real grains
//   sweep      every point of a scene's [sweep], with fitted power laws
//   reproduce  the study of the paper's claims (src/study/), or its quick plan
//   render     a run folder or a scene as a video (with the spectrum panel and sound)
//   explore    the interactive explorer: a window, a browser, or a scripted demo
//   export     a run's state as a LAMMPS dump, extended XYZ or LAMMPS data file
//   run-data   a LAMMPS data file with LAMMPS-style parameters (the cross-code workload)

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "analysis/bed_modes.hpp"
#include "analysis/spectrum.hpp"
#include "run/progress.hpp"
#ifdef BOOMING_WITH_RENDER
#include "app/explorer.hpp"
#include "app/render_command.hpp"
#include "render/gl_context.hpp"
#include "render/video_encoder.hpp"
#endif
#include "app/analysis_outputs.hpp"
#include "app/hertz_command.hpp"
#include "app/reproduce_command.hpp"
#include "app/sonify_command.hpp"
#include "study/point_pool.hpp"
#include "study/segment_runner.hpp"
#include "app/sweep_command.hpp"
#include "core/engine.hpp"
#include "core/protocol.hpp"
#include "io/errors.hpp"
#include "io/export.hpp"
#include "io/h5md.hpp"
#include "io/lammps_data.hpp"
#include "io/text_file.hpp"
#include "run/runner.hpp"
#include "run/stop_request.hpp"
#include "scene/scene.hpp"
#include "sound/sonify.hpp"

namespace fs = std::filesystem;
using namespace booming;

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using run::StageProgress;

struct SceneRunOptions {
  std::string scene = "teaching-demo";
  std::vector<std::string> overrides;
  fs::path output;
  fs::path resume;
  bool force = false;
};

scene::Scene resolveScene(const std::string& nameOrPath, const std::vector<std::string>& overrides) {
  scene::Scene s = scene::loadScene(scene::resolveScenePath(nameOrPath));
  for (const auto& o : overrides) scene::applyOverride(s, o);
  scene::validate(s, "the scene after --set");
  return s;
}

void printResult(const run::RunResult& r, const fs::path& out) {
  for (const auto& s : r.stages) {
    fmt::print("  {:<5} {:>9} steps  {:>8.2f} sqrt(d/g)  {:>8.1f} s  {:.3e} grain-steps/s\n", s.name, s.steps,
               s.simulatedTime, s.wallSeconds, s.wallSeconds > 0 ? s.steps * double(s.grains) / s.wallSeconds : 0.0);
  }
  fmt::print("wrote {} ({} grains, {} mobile, nL = {:.2f}, chain-model f = {:.4f} sqrt(g/d), {} samples, {} frames, "
             "{:.1f} s)\n",
             out.string(), r.grains, r.mobile, r.layers, r.chainFrequency, r.samples, r.frames, r.wallSeconds);
}

// The cost of a scene, stated before it runs: the time step each stiffness needs and the work it adds up to.
void printCost(const scene::Scene& s) {
  const double lightest = std::pow(1.0 - s.sigma, 3.0);
  const core::TimeStepChoice final = s.timeStepAt(s.kn, lightest);
  const double prepDt = s.timeStepAt(s.preparationKn(), lightest).dt;
  const bool fromPour = s.startFrom() == scene::StartFrom::Pour;
  const double prepTime = fromPour ? s.pourTime + s.tiltTime : 0.0;
  const double rampTime = fromPour || s.stage == "ramp" ? s.rampTime : 0.0;
  const double steps = prepTime / prepDt + rampTime / std::sqrt(prepDt * final.dt) +
                       (s.runSteps > 0 ? static_cast<double>(s.runSteps) : s.runTime / final.dt);
  const double grainSteps = steps * static_cast<double>(s.count);
  // grain-steps/s on 2 cores: 2e7 is typical of the small flowing beds (the teaching demo); the dense 32,000-grain
  // chute benchmark runs at 4.9e7 (docs/performance.md).
  constexpr double kRate = 2e7;
  std::string tc = final.collisionTime > 0.0
                       ? fmt::format(", t_c = {:.3g} ({}t_c/dt = {:.0f})", final.collisionTime,
                                     s.law == core::NormalLaw::Hooke ? "" : fmt::format("impacts at {:g} sqrt(gd), ", s.impactSpeed),
                                     final.stepsPerCollision)
                       : "";
  fmt::print("cost: {} contacts, kn = {:.4g} mg/d{}; dt = {:.3g} sqrt(d/g){}: {:.3g} steps, {:.3g} grain-steps, "
             "about {} at {:.0e} grain-steps/s (the stated time may end early)\n",
             scene::toString(s.law), s.kn, s.material() ? fmt::format(" ({} at d = {:g} m)", s.materialName, s.diameter) : "", final.dt,
             tc, steps, grainSteps, run::formatDuration(grainSteps / kRate), kRate);
  if (final.warning) fmt::print("warning: {}\n", *final.warning);
  std::fflush(stdout);
}

int runScene(const SceneRunOptions& o, int threads, bool threadsGiven) {
  run::catchStopSignals();  // TERM, INT, HUP: the runner checkpoints at its next chunk and throws run::Stopped
  run::StageProgress progress;
  if (!o.resume.empty()) {
    if (!fs::exists(o.resume / "state.h5") && !fs::exists(o.resume / "state.prev.h5")) {
      throw UsageError(fmt::format("{} holds no state.h5 checkpoint to resume from", o.resume.string()));
    }
    if (fs::exists(o.resume / "summary.json")) {
      throw UsageError(fmt::format("{} holds a finished run (summary.json): nothing to resume", o.resume.string()));
    }
    auto runner = run::Runner::resume(o.resume, &progress, threadsGiven ? threads : 0);
    const run::ResumePoint& from = runner->resumedFrom();
    if (!from.note.empty()) fmt::print("warning: {}\n", from.note);
    fmt::print("resuming from {}{}: the {} stage at t = {:.4g} sqrt(d/g)\n", from.file.string(),
               from.note.empty() ? "" : " (the checkpoint before it)", scene::toString(from.stage), from.time);
    std::fflush(stdout);
    printResult(runner->run(), o.resume);
    return 0;
  }
  scene::Scene s = resolveScene(o.scene, o.overrides);
  if (threadsGiven) s.threads = threads;
  const fs::path root = o.output.empty() ? fs::path("recordings") / s.name : o.output;
  const auto runs = scene::expandSweep(s);
  // Every folder is checked before the first run starts, so a sweep never stops half-way on a clash.
  std::vector<fs::path> existing;
  for (const auto& r : runs) {
    for (const auto& f : run::outputFiles()) {
      if (fs::exists(root / r.folder / f)) existing.push_back(root / r.folder / f);
    }
  }
  if (!existing.empty() && !o.force) {
    throw UsageError(fmt::format("{} already holds a result: choose another folder with -o, continue it with "
                                 "--resume {}, or pass --force to replace it",
                                 existing.front().string(), existing.front().parent_path().string()));
  }
  if (runs.size() == 1) {
    const fs::path out = root / runs.front().folder;
    run::Runner runner(runs.front().scene, out, &progress);  // every parameter is checked before anything is written
    printCost(runs.front().scene);
    fs::create_directories(out);
    for (const auto& f : run::outputFiles()) fs::remove(out / f);
    printResult(runner.run(), out);
    return 0;
  }
  // A [sweep]: its points through the study's segment runner (two processes of one engine thread, or the MPI
  // ranks), each with its log beside its folder; `booming sweep` also analyses them.
  const std::unique_ptr<study::SegmentRunner> runner = study::makeSegmentRunner(2, true);
  for (const auto& r : runs) runner->expect(study::pointCost(r.scene));
  std::size_t next = 0;
  std::vector<std::string> failures;
  while (true) {
    while (failures.empty() && next < runs.size() && runner->idleWorker()) {
      const auto& r = runs[next++];
      fmt::print("sweep: {} ({} of {})\n", r.folder, next, runs.size());
      printCost(r.scene);
      fs::create_directories((root / r.folder).parent_path());
      runner->start(r.folder, r.scene, root / r.folder, study::pointCost(r.scene));
    }
    if (!runner->busy()) break;
    const auto finished = runner->waitOne();
    if (!finished.failure.empty()) failures.push_back(finished.failure);
    else fmt::print("sweep: {} done: {}\n", finished.name, (root / finished.name).string());
  }
  if (!failures.empty()) throw std::runtime_error(fmt::format("{} run(s) failed: {}", failures.size(), failures.front()));
  return 0;
}

int printScene(const std::string& name, const std::vector<std::string>& overrides, bool defaults, bool list) {
  if (list) {
    for (const auto& n : scene::shippedScenes()) fmt::print("{}\n", n);
    return 0;
  }
  scene::Scene s;
  if (!defaults) {
    s = resolveScene(name, overrides);
  } else {
    for (const auto& o : overrides) scene::applyOverride(s, o);
  }
  fmt::print("{}", scene::toToml(s));
  return 0;
}

int analyseRun(const fs::path& dir, const analysis::AnalysisWindow& window, bool force) {
  const analysis::BedModeReport r = app::analyseWhereItRings(dir, window);
  const fs::path out = dir / "analysis.json";
  if (fs::exists(out) && !force) {
    throw UsageError(fmt::format("{} exists: pass --force to replace it", out.string()));
  }
  io::writeTextAtomically(out, r.json());
  app::writeSpectrumFile(dir / "spectrum.h5", r);
  const auto plots = app::writeAnalysisPlots(dir, r);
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
  return 0;
}

struct ExportOptions {
  fs::path dir;
  std::string format;
  fs::path output;
  bool force = false;
};

int exportState(const ExportOptions& o) {
  const fs::path statePath = fs::is_directory(o.dir) ? o.dir / "state.h5" : o.dir;
  io::SavedState state = io::readState(statePath);
  const std::string extension = o.format == "extxyz" ? ".extxyz" : o.format == "lammps-data" ? ".data" : ".dump";
  const fs::path out = o.output.empty() ? statePath.parent_path() / ("state" + extension) : o.output;
  if (fs::exists(out) && !o.force) {
    throw UsageError(fmt::format("{} exists: choose another -o or pass --force", out.string()));
  }
  const auto [zlo, zhi] = io::openZExtent(state.particles);
  if (o.format == "lammps-dump") {
    io::writeLammpsDump(out, state.particles, state.box, state.step, zlo, zhi);
  } else if (o.format == "extxyz") {
    io::writeExtxyz(out, state.particles, state.box, state.time, zlo, zhi);
  } else {
    io::writeLammpsData(out, state.particles, state.box, zlo, zhi,
                        fmt::format("booming state {} at step {}", statePath.string(), state.step));
  }
  fmt::print("wrote {} ({} grains, step {})\n", out.string(), state.particles.size(), state.step);
  return 0;
}

struct DataRunOptions {
  fs::path data;
  std::int64_t steps = 100;
  double kn = 2e5;
  std::optional<double> kt;
  double gammaN = 50.0;
  double gammaT = 0.0;
  double mu = 0.5;
  double theta = 26.0;
  double dt = 1e-4;
  double skin = 0.1;
  std::vector<int> fixedTypes{2};
  std::string law = "hooke";
  fs::path output;
  bool force = false;
  bool energyAudit = false;
};

int runDataFile(const DataRunOptions& o, int threads) {
  io::LammpsData data = io::readLammpsData(o.data, o.fixedTypes);
  core::EngineConfig config;
  config.contact.law = o.law == "hertz" ? core::NormalLaw::Hertz : core::NormalLaw::Hooke;
  config.contact.kn = o.kn;
  config.contact.kt = o.kt.value_or(2.0 / 7.0 * o.kn);
  config.contact.gammaN = o.gammaN;
  config.contact.gammaT = o.gammaT;
  config.contact.mu = o.mu;
  config.dt = o.dt;
  config.skin = o.skin;
  config.gravity = core::chuteGravity(o.theta);
  config.threads = threads;
  config.energyAudit = o.energyAudit;
  if (!o.output.empty() && fs::exists(o.output) && !o.force) {
    throw UsageError(fmt::format("{} exists: choose another -o or pass --force", o.output.string()));
  }
  core::Engine engine(std::move(data.particles), data.box, config);
  fmt::print("step {:>8}  ke_translational {:.10f}  ke_rotational {:.10f}\n", 0,
             engine.translationalKineticEnergy(), engine.rotationalKineticEnergy());
  run::ProgressBar progress("run-data", o.steps, run::ProgressUnit::Steps, static_cast<std::int64_t>(engine.particles().size()));
  engine.setup();
  const std::int64_t chunk = std::max<std::int64_t>(1, o.steps / 100);
  for (std::int64_t done = 0; done < o.steps;) {
    const std::int64_t n = std::min(chunk, o.steps - done);
    engine.run(n);
    done += n;
    progress.update(done, engine.time());
  }
  progress.finish(engine.time());
  const double wall = progress.elapsedSeconds();
  fmt::print("step {:>8}  ke_translational {:.10f}  ke_rotational {:.10f}\n", engine.stepCount(),
             engine.translationalKineticEnergy(), engine.rotationalKineticEnergy());
  fmt::print("wall {:.3f} s  {:.4e} atom-steps/s  threads {}  rebuilds {}  pairs {}  contacts {}\n", wall,
             static_cast<double>(o.steps) * static_cast<double>(engine.particles().size()) / wall, threads,
             engine.stats().rebuilds, engine.stats().pairs, engine.stats().contacts);
  if (o.energyAudit) {
    const core::EnergyLedger l = engine.energyLedger();
    fmt::print("energy (m g d): gravity {:.8g} = kinetic + elastic change {:.8g} + dashpots {:.8g} + tangential {:.8g} + "
               "residual {:.3e} ({:.2e} of the energy that flowed and is held)\n",
               l.gravity, l.kinetic + l.normalElastic - l.start, l.normalDamping, l.tangential, l.residual(),
               l.residual() / l.scale());
  }
  if (!o.output.empty()) {
    io::writeLammpsData(o.output, engine.particles(), engine.box(), data.zlo, data.zhi,
                        fmt::format("booming run-data {} after {} steps", o.data.string(), o.steps));
  }
  return 0;
}

}  // namespace

namespace {

// The exit codes (README.md): 2 bad input (a scene, a file, an option, a parameter, a damaged file of ours),
// 3 the watchdog stopped the run, 4 the operating system refused (no space, no permission, a read-only
// folder, a path that vanished); anything else that fails, 1.
int exitCodeFor(const std::exception& e) {
  if (dynamic_cast<const run::WatchdogError*>(&e)) return 3;  // the run stopped itself: cause and fix named
  if (dynamic_cast<const io::SystemError*>(&e) || dynamic_cast<const fs::filesystem_error*>(&e)) return 4;
#ifdef BOOMING_WITH_RENDER
  if (const auto* video = dynamic_cast<const render::EncodeError*>(&e); video && video->systemError != 0) return 4;
#endif
  const bool badInput = dynamic_cast<const core::ParameterError*>(&e) || dynamic_cast<const io::FormatError*>(&e) ||
                        dynamic_cast<const scene::SceneError*>(&e) || dynamic_cast<const sound::SoundError*>(&e) ||
                        dynamic_cast<const UsageError*>(&e) || dynamic_cast<const std::invalid_argument*>(&e)
#ifdef BOOMING_WITH_RENDER
                        || dynamic_cast<const render::RenderError*>(&e) || dynamic_cast<const app::ExploreError*>(&e)
#endif
      ;
  return badInput ? 2 : 1;
}

// "cannot create directories PATH: the system's reason and what to do" from the standard library's
// "filesystem error: cannot create directories: Read-only file system [PATH]".
std::string describe(const fs::filesystem_error& e) {
  std::string operation = e.what();
  const std::string prefix = "filesystem error: ";
  if (operation.rfind(prefix, 0) == 0) operation = operation.substr(prefix.size());
  const std::size_t reason = operation.find(": " + e.code().message());
  if (reason != std::string::npos) operation = operation.substr(0, reason);
  const std::string paths = e.path1().string() + (e.path2().empty() ? "" : " to " + e.path2().string());
  return fmt::format("{} {}: {}", operation, paths, io::systemReason(e.code().value(), e.path1()));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"booming: DEM explorer of granular chute flow and the sound of booming dunes"};
  cli.require_subcommand(1);
  int threads = 2;
  auto* threadsOption =
      cli.add_option("--threads", threads, "Worker threads (results do not depend on it)")->check(CLI::Range(1, 256));
  std::string accuracy;
  cli.add_option("--accuracy", accuracy,
                 "A measured speed/accuracy preset for a scene: draft (t_c/dt 20, about 2.5x faster), default (50), "
                 "reference (200); docs/accuracy.md")
      ->check(CLI::IsMember({"draft", "default", "reference"}));

  SceneRunOptions run;
  auto* runCmd = cli.add_subcommand("run", "Run a scene through the protocol (pour, tilt, ramp, run); outputs in "
                                           "recordings/<scene>/ (state.h5, series.h5, summary.json)");
  runCmd->add_option("scene", run.scene, "A shipped scene's name (booming scene --list) or a TOML file")
      ->capture_default_str();
  runCmd->add_option("--set", run.overrides, "Override a key: --set contact.kn=2e4 (repeatable)");
  runCmd->add_option("-o,--output", run.output, "Output folder (default recordings/<scene.name>/)");
  runCmd->add_option("--resume", run.resume, "Continue the run whose checkpoint is DIR/state.h5");
  runCmd->add_flag("--force", run.force, "Replace an existing result in the output folder");

  std::string sceneName = "teaching-demo";
  std::vector<std::string> sceneOverrides;
  bool sceneDefaults = false;
  bool sceneList = false;
  auto* sceneCmd = cli.add_subcommand("scene", "Print a scene as complete TOML (every key, with units)");
  sceneCmd->add_option("scene", sceneName, "A shipped scene's name or a TOML file")->capture_default_str();
  sceneCmd->add_flag("--defaults", sceneDefaults, "Print the complete default scene (the paper's values)");
  sceneCmd->add_flag("--list", sceneList, "List the shipped scenes");
  sceneCmd->add_option("--set", sceneOverrides, "Override a key (repeatable)");

  fs::path analyseDir;
  analysis::AnalysisWindow analyseWindow;
  bool analyseForce = false;
  auto* analyseCmd = cli.add_subcommand("analyse", "The bed's lowest vertical mode from a run's series.h5: "
                                                   "peak frequency, peak over background, bottom-top coherence");
  analyseCmd->alias("analyze");
  analyseCmd->add_option("dir", analyseDir, "A run folder")->required();
  analyseCmd->add_option("--from", analyseWindow.from, "Analyse samples from this time on, sqrt(d/g)");
  analyseCmd->add_option("--after-stop", analyseWindow.afterStop,
                         "Analyse from this long after the flow stopped (|vx_bed| < 1e-2 for good), sqrt(d/g)");
  analyseCmd->add_option("--length", analyseWindow.length, "Length of the analysed window, sqrt(d/g)");
  analyseCmd->add_flag("--force", analyseForce, "Replace an existing analysis.json");

#ifdef BOOMING_WITH_RENDER
  app::RenderOptions renderOptions;
  auto* renderCmd = cli.add_subcommand("render", "An MP4 video of the bed (colour by vz): of a finished run's "
                                                 "trajectory.h5, or of a scene simulated and rendered at once");
  renderCmd->add_option("source", renderOptions.source,
                        "A run folder with trajectory.h5, or a scene (shipped name or TOML file) to simulate")
      ->required();
  renderCmd->add_option("--set", renderOptions.overrides, "A scene: override a key (repeatable)");
  renderCmd->add_option("--run-dir", renderOptions.runDir, "A scene: its run's folder (default recordings/<scene>/)");
  renderCmd->add_option("-o,--output", renderOptions.output, "Video file (default <run folder>/video.mp4)");
  renderCmd->add_option("--camera", renderOptions.camera, "side | oblique | top")->capture_default_str();
  renderCmd->add_option("--color", renderOptions.colour,
                        "vz | speed | vx | height | mobile | mode (vz band-passed around the mode frequency)")
      ->capture_default_str();
  renderCmd->add_option("--mode-band", renderOptions.modeBand,
                        "The mode filter's bandwidth as a fraction of the mode frequency")
      ->capture_default_str()
      ->check(CLI::Range(0.02, 1.5));
  renderCmd->add_option("--size", renderOptions.size, "WIDTHxHEIGHT (even)")->capture_default_str();
  renderCmd->add_option("--fps", renderOptions.fps, "Video frames per second (one trajectory frame each)")
      ->capture_default_str();
  renderCmd->add_option("--range", renderOptions.range, "Colour range (default: an envelope of the 80th percentile of |value|)");
  renderCmd->add_option("--orbit", renderOptions.orbit, "Turn the camera about the vertical, degrees");
  renderCmd->add_option("--zoom", renderOptions.zoom, "Zoom factor (> 1 closer)");
  renderCmd->add_flag("--force", renderOptions.force, "Replace an existing video");
  renderCmd->add_flag("!--no-panel", renderOptions.panel, "Leave out the spectrum panel");
  renderCmd->add_flag("--audio", renderOptions.audio,
                      "Add a soundtrack: the bed's vz at the physical scale of --diameter, in sync with the picture");
  renderCmd->add_option("--diameter", renderOptions.diameter, "Grain diameter d for the panel's Hz and N/m, m")
      ->capture_default_str()
      ->check(CLI::Range(1e-7, 1.0));

  app::ExploreOptions exploreOptions;
  auto* exploreCmd = cli.add_subcommand(
      "explore", "The interactive explorer: the bed, its spectrum and controls, live (a window, a browser with --serve, "
                 "or a scripted demo video with --script)");
  exploreCmd->add_option("scene", exploreOptions.source, "Scene (shipped name or TOML file)")->capture_default_str();
  exploreCmd->add_option("--set", exploreOptions.overrides, "Override a scene key (repeatable)");
  exploreCmd->add_option("--size", exploreOptions.size, "WIDTHxHEIGHT of the frame (even)")->capture_default_str();
  exploreCmd->add_option("--diameter", exploreOptions.diameter, "Grain diameter d for Hz and the sound, m")
      ->capture_default_str()
      ->check(CLI::Range(1e-7, 1.0));
  exploreCmd->add_option("--serve", exploreOptions.serve,
                         "Serve the frames to a browser on this port (0: any free port), input back from the page");
  exploreCmd->add_option("--bind", exploreOptions.bind, "Address to serve on (default localhost only)")->capture_default_str();
  exploreCmd->add_flag("--window", exploreOptions.window, "A window as well as --serve");
  exploreCmd->add_flag("--headless", exploreOptions.headless, "No window (with --serve)");
  exploreCmd->add_option("--script", exploreOptions.script,
                         "A demo script (TOML: timed actions): runs headless, in lockstep, into a video with sound")
      ->check(CLI::ExistingFile);
  exploreCmd->add_option("--state-file", exploreOptions.stateFile, "Rewrite the explorer's state (JSON) here 4 times a second");
  exploreCmd->add_option("-o,--output", exploreOptions.output, "Folder for records, screenshots, sounds and the prepared bed")
      ->capture_default_str();
  exploreCmd->add_option("--quit-after", exploreOptions.quitAfter, "Quit after this many wall seconds (0: when closed)");
  exploreCmd->add_flag("--force", exploreOptions.force, "A script may replace its video");
#endif

  app::SweepOptions sweepOptions;
  auto* sweepCmd = cli.add_subcommand("sweep", "Run and analyse every point of a scene's [sweep]; one results table "
                                               "(sweep.csv, sweep.h5) with fitted power laws (fits.json, sweep.png). "
                                               "Reruns skip done points; mpirun -n K spreads them");
  sweepCmd->add_option("scene", sweepOptions.scene, "A scene with a [sweep] (shipped name or TOML file)")->required();
  sweepCmd->add_option("--set", sweepOptions.overrides, "Override a key (repeatable)");
  sweepCmd->add_option("-o,--output", sweepOptions.output, "Output folder (default recordings/<scene.name>/)");
  sweepCmd->add_flag("--force", sweepOptions.force, "Rerun the points already done");
  sweepCmd->add_option("--from", sweepOptions.window.from, "Analyse each run from this time on, sqrt(d/g)");
  sweepCmd->add_option("--after-stop", sweepOptions.window.afterStop, "Analyse each run from this long after its flow stopped");
  sweepCmd->add_option("--length", sweepOptions.window.length, "Length of each analysed window, sqrt(d/g)");
  sweepCmd->add_option("--jobs", sweepOptions.jobs, "Runs at once, each in its own process with one engine thread")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));

  app::ReproduceOptions reproduceOptions;
  auto* reproduceCmd = cli.add_subcommand("reproduce", "The paper's study beside its statements: "
                                                       "recordings/reproduce/report.md with plots (resumable)");
  reproduceCmd->add_flag("--quick", reproduceOptions.quick,
                         "From the shipped steady states, 3 stiffnesses, 3 depths, 40 sqrt(d/g) records (about 15 minutes)");
  reproduceCmd->add_flag("--smoke", reproduceOptions.smoke,
                         "The study's machinery on beds of a few hundred grains in about a minute (a check, not the paper)");
  reproduceCmd->add_option("-o,--output", reproduceOptions.output, "Output folder")->capture_default_str();
  reproduceCmd->add_flag("--force", reproduceOptions.force, "Rerun the points already done");
  reproduceCmd->add_option("--jobs", reproduceOptions.jobs,
                           "Points at once, each in its own process with one engine thread (1: one at a time, with --threads)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  reproduceCmd->add_option("--diameter", reproduceOptions.diameter, "Grain diameter d for the Hz, m")->capture_default_str();
  reproduceCmd->add_flag("--dry-run", reproduceOptions.dryRun, "Print what the study has done and runs next; run nothing");
  reproduceCmd->add_flag("--report-only", reproduceOptions.reportOnly,
                         "Write the study's report and figures from what it has done so far; run nothing");

  app::HertzOptions hertzOptions;
  auto* hertzCmd = cli.add_subcommand("hertz", "The paper's Hertz estimate for real grains: K, kn d/mg, kn in N/m, the "
                                               "overlap, the chain model's Hz and the softening for the dunes' Hz");
  hertzCmd->add_option("--diameter", hertzOptions.diameter, "Grain diameter d, m")->capture_default_str()->check(CLI::PositiveNumber);
  hertzCmd->add_option("--layers", hertzOptions.layers, "Depth of the bed nL = H/d")->capture_default_str()->check(CLI::PositiveNumber);
  hertzCmd->add_option("--young", hertzOptions.material.young, "Young's modulus E, Pa (glass)")->capture_default_str()->check(CLI::PositiveNumber);
  hertzCmd->add_option("--poisson", hertzOptions.material.poisson, "Poisson ratio nu")->capture_default_str()->check(CLI::Range(-0.99, 0.49));
  hertzCmd->add_option("--density", hertzOptions.material.density, "Grain density rho, kg/m^3")->capture_default_str()->check(CLI::PositiveNumber);
  hertzCmd->add_option("--gravity", hertzOptions.material.gravity, "g, m/s^2 (the paper's 10)")->capture_default_str()->check(CLI::PositiveNumber);
  hertzCmd->add_option("--contact", hertzOptions.contact, "paper (Eq. 1, sphere on flat) | sphere-sphere")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "sphere-sphere"}));
  hertzCmd->add_option("--dunes", hertzOptions.dunes, "The singing dunes' frequency to compare with, Hz")->capture_default_str();
  hertzCmd->add_flag("--json", hertzOptions.json, "Print JSON");
  hertzCmd->add_option("--plot", hertzOptions.plot, "Write the paper's Fig. 4 (kn d/mg against d) as PNG");

  app::SonifyOptions sonifyOptions;
  auto* sonifyCmd = cli.add_subcommand("sonify", "Hear the bed at the physical scale of a grain diameter: WAV or FLAC");
  sonifyCmd->add_option("dir", sonifyOptions.dir, "A run folder (series.h5)")->required();
  sonifyCmd->add_option("--mode", sonifyOptions.mode,
                        "audify (the signal itself) | synth (a tone at the measured peak) | extrapolate (the tone "
                        "of a real bed by the paper's scaling laws)")
      ->capture_default_str()
      ->check(CLI::IsMember({"audify", "synth", "extrapolate"}));
  sonifyCmd->add_option("--layers", sonifyOptions.layers, "extrapolate: the target depth nL")->capture_default_str();
  sonifyCmd->add_option("--stiffness", sonifyOptions.stiffness,
                        "extrapolate: hertz (glass at --diameter and --layers) | simulated | a kn d/mg value")
      ->capture_default_str();
  sonifyCmd->add_option("--softer", sonifyOptions.softer, "extrapolate: divide the target stiffness by this")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sonifyCmd->add_option("--contact", sonifyOptions.contact, "extrapolate: Hertz prefactor, paper | sphere-sphere")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "sphere-sphere"}));
  sonifyCmd->add_option("--observable", sonifyOptions.observable, "The series to audify (vz_bed, vz_top, ke_translational)")
      ->capture_default_str();
  sonifyCmd->add_option("--diameter", sonifyOptions.diameter, "Grain diameter d, m")->capture_default_str()->check(CLI::Range(1e-7, 1.0));
  sonifyCmd->add_option("--gravity", sonifyOptions.gravity, "g, m/s^2")->capture_default_str()->check(CLI::PositiveNumber);
  sonifyCmd->add_option("--duration", sonifyOptions.duration, "Seconds of sound")->capture_default_str()->check(CLI::Range(0.01, 600.0));
  sonifyCmd->add_option("--from", sonifyOptions.window.from,
                        "audify: play from this time on, sqrt(d/g) (default: where the bed rings, as analyse chooses)");
  sonifyCmd->add_option("--after-stop", sonifyOptions.window.afterStop, "audify: play from this long after the flow stopped");
  sonifyCmd->add_option("--length", sonifyOptions.window.length, "audify: the length of the record played, sqrt(d/g)");
  sonifyCmd->add_option("--loudness", sonifyOptions.loudness, "Integrated loudness of the clip (ITU-R BS.1770), LUFS")
      ->capture_default_str()
      ->check(CLI::Range(-60.0, -1.0));
  sonifyCmd->add_option("-o,--output", sonifyOptions.output, "Audio file, .wav (float) or .flac (24-bit)");
  sonifyCmd->add_flag("--force", sonifyOptions.force, "Replace an existing file");

  ExportOptions exportOptions;
  auto* exportCmd = cli.add_subcommand("export", "Export a run's state.h5 for OVITO or LAMMPS");
  exportCmd->add_option("dir", exportOptions.dir, "A run folder (or a state.h5 file)")->required();
  exportCmd->add_option("--format", exportOptions.format, "lammps-dump | extxyz | lammps-data")
      ->required()
      ->check(CLI::IsMember({"lammps-dump", "extxyz", "lammps-data"}));
  exportCmd->add_option("-o,--output", exportOptions.output, "Output file (default DIR/state.dump|.extxyz|.data)");
  exportCmd->add_flag("--force", exportOptions.force, "Replace an existing output file");

  DataRunOptions data;
  auto* dataCmd = cli.add_subcommand("run-data", "Run a LAMMPS data file (atom_style sphere) as LAMMPS's chute benchmark does");
  dataCmd->add_option("file", data.data, "LAMMPS data file (plain or .gz)")->required();
  dataCmd->add_option("--steps", data.steps, "Number of time steps")->check(CLI::NonNegativeNumber);
  dataCmd->add_option("--kn", data.kn, "Normal stiffness, mg/d");
  dataCmd->add_option("--kt", data.kt, "Tangential stiffness, mg/d (default 2 kn / 7)");
  dataCmd->add_option("--gamma-n", data.gammaN, "Normal damping per unit effective mass, sqrt(g/d)");
  dataCmd->add_option("--gamma-t", data.gammaT, "Tangential damping per unit effective mass");
  dataCmd->add_option("--mu", data.mu, "Friction coefficient");
  dataCmd->add_option("--theta", data.theta, "Chute inclination, degrees");
  dataCmd->add_option("--dt", data.dt, "Time step, sqrt(d/g)");
  dataCmd->add_option("--skin", data.skin, "Neighbour skin, d");
  dataCmd->add_option("--fixed-type", data.fixedTypes, "Atom types that are fixed (the base)");
  dataCmd->add_option("--law", data.law, "Contact law")->check(CLI::IsMember({"hooke", "hertz"}));
  dataCmd->add_option("-o,--output", data.output, "Write the final state as a LAMMPS data file");
  dataCmd->add_flag("--force", data.force, "Replace an existing output file");
  dataCmd->add_flag("--energy-audit", data.energyAudit, "Keep the energy ledger and print the balance");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (!accuracy.empty()) {  // the same as --set integration.accuracy=PRESET for every command that takes a scene
      const std::string preset = "integration.accuracy=" + accuracy;
      for (auto* overrides : {&run.overrides, &sceneOverrides, &sweepOptions.overrides
#ifdef BOOMING_WITH_RENDER
                              , &renderOptions.overrides, &exploreOptions.overrides
#endif
           }) {
        overrides->insert(overrides->begin(), preset);
      }
    }
    if (runCmd->parsed()) return runScene(run, threads, threadsOption->count() > 0);
    if (sceneCmd->parsed()) return printScene(sceneName, sceneOverrides, sceneDefaults, sceneList);
    if (exportCmd->parsed()) return exportState(exportOptions);
    if (analyseCmd->parsed()) return analyseRun(analyseDir, analyseWindow, analyseForce);
    if (sonifyCmd->parsed()) return app::sonifyCommand(sonifyOptions);
    if (hertzCmd->parsed()) return app::hertzCommand(hertzOptions);
    if (reproduceCmd->parsed()) {
      if (threadsOption->count() > 0) reproduceOptions.threads = threads;
      return app::reproduceCommand(reproduceOptions);
    }
    if (sweepCmd->parsed()) return app::sweepCommand(sweepOptions);
#ifdef BOOMING_WITH_RENDER
    if (renderCmd->parsed()) {
      if (threadsOption->count() > 0) renderOptions.threads = threads;
      return app::renderCommand(renderOptions);
    }
    if (exploreCmd->parsed()) {
      if (threadsOption->count() > 0) exploreOptions.threads = threads;
      return app::exploreCommand(exploreOptions);
    }
#endif
    if (dataCmd->parsed()) return runDataFile(data, threads);
  } catch (const run::Stopped& e) {
    fmt::print(stderr, "\n{}\n", e.what());
    return run::stopExitCode(e.signal);
  } catch (const fs::filesystem_error& e) {
    fmt::print(stderr, "error: {}\n", describe(e));
    return exitCodeFor(e);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    const int code = exitCodeFor(e);
    if (code == 4) {
      // A write the system refused (a full disk) can leave HDF5 holding a file it failed to close; its exit
      // handler would try that file's writes again, and has crashed doing so. Every file of ours is closed
      // or abandoned by now: leave without it.
      std::fflush(nullptr);
      std::_Exit(code);
    }
    return code;
  }
  return 0;
}

// booming run: a scene through the protocol (pour, tilt, ramp, run), or every point of its [sweep]; outputs
// under recordings/<scene>/. With --resume, a stopped run continued from its checkpoint.

#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "app/commands/commands.hpp"
#include "run/progress.hpp"
#include "run/runner.hpp"
#include "run/stop_request.hpp"
#include "study/point_pool.hpp"
#include "study/segment_runner.hpp"

namespace booming::app::commands {

namespace fs = std::filesystem;

namespace {

struct SceneRunOptions {
  std::string scene = "teaching-demo";
  std::vector<std::string> overrides;
  fs::path output;
  fs::path resume;
  bool force = false;
};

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

int resumeRun(const fs::path& dir, run::StageProgress& progress, int threads) {
  if (!fs::exists(dir / "state.h5") && !fs::exists(dir / "state.prev.h5")) {
    throw UsageError(fmt::format("{} holds no state.h5 checkpoint to resume from", dir.string()));
  }
  if (fs::exists(dir / "summary.json")) {
    throw UsageError(fmt::format("{} holds a finished run (summary.json): nothing to resume", dir.string()));
  }
  auto runner = run::Runner::resume(dir, &progress, threads);
  const run::ResumePoint& from = runner->resumedFrom();
  if (!from.note.empty()) fmt::print("warning: {}\n", from.note);
  fmt::print("resuming from {}{}: the {} stage at t = {:.4g} sqrt(d/g)\n", from.file.string(),
             from.note.empty() ? "" : " (the checkpoint before it)", scene::toString(from.stage), from.time);
  std::fflush(stdout);
  printResult(runner->run(), dir);
  return 0;
}

// A [sweep]: its points through the study's segment runner (two processes of one engine thread, or the MPI
// ranks), each with its log beside its folder; `booming sweep` also analyses them.
int runSweepPoints(const std::vector<scene::SweepRun>& runs, const fs::path& root) {
  const std::unique_ptr<study::SegmentRunner> runner = study::makeSegmentRunner(2, true, "sweep");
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

int runScene(const SceneRunOptions& o, int threads, bool threadsGiven) {
  run::catchStopSignals();  // TERM, INT, HUP: the runner checkpoints at its next chunk and throws run::Stopped
  run::StageProgress progress;
  if (!o.resume.empty()) return resumeRun(o.resume, progress, threadsGiven ? threads : 0);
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
  if (runs.size() > 1) return runSweepPoints(runs, root);
  const fs::path out = root / runs.front().folder;
  run::Runner runner(runs.front().scene, out, &progress);  // every parameter is checked before anything is written
  printCost(runs.front().scene);
  fs::create_directories(out);
  for (const auto& f : run::outputFiles()) fs::remove(out / f);
  printResult(runner.run(), out);
  return 0;
}

}  // namespace

Command addRun(CLI::App& cli) {
  auto o = std::make_shared<SceneRunOptions>();
  auto* cmd = cli.add_subcommand("run", "Run a scene through the protocol (pour, tilt, ramp, run); outputs in "
                                        "recordings/<scene>/ (state.h5, series.h5, summary.json)");
  cmd->add_option("scene", o->scene, "A shipped scene's name (booming scene --list) or a TOML file")
      ->capture_default_str();
  cmd->add_option("--set", o->overrides, "Override a key: --set contact.kn=2e4 (repeatable)");
  cmd->add_option("-o,--output", o->output, "Output folder (default recordings/<scene.name>/)");
  cmd->add_option("--resume", o->resume, "Continue the run whose checkpoint is DIR/state.h5");
  cmd->add_flag("--force", o->force, "Replace an existing result in the output folder");
  return {cmd, [o](const Globals& g) {
            g.applyAccuracy(o->overrides);
            return runScene(*o, g.threads, g.threadsGiven);
          }};
}

}  // namespace booming::app::commands

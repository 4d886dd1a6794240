#include "run/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include "core/engine.hpp"
#include "core/observables.hpp"
#include "core/protocol.hpp"
#include "io/errors.hpp"
#include "io/h5md.hpp"
#include "io/json.hpp"
#include "io/lammps_data.hpp"
#include "io/text_file.hpp"
#include "run/ramp.hpp"
#include "run/stop_request.hpp"

namespace booming::run {

namespace fs = std::filesystem;

namespace {

using scene::Stage;
constexpr Stage kStages[] = {Stage::Pour, Stage::Tilt, Stage::Ramp, Stage::Run};
constexpr double kCheckEvery = 0.25;    // sqrt(d/g): settle and fallen-grain checks during preparation
constexpr double kFlushSeconds = 2.0;   // wall time between series.h5 flushes

Stage nextStage(Stage stage) {
  return stage == Stage::Run || stage == Stage::Done ? Stage::Done : static_cast<Stage>(static_cast<int>(stage) + 1);
}

// start.jitter: every mobile grain moved by a uniform random displacement in [-j, j]^3 (scene.seed), so that
// runs from one saved state form an ensemble (the flow is chaotic: they decorrelate within a few sqrt(d/g)).
void jitter(core::Particles& p, double amount, std::mt19937_64& rng) {
  if (!(amount > 0.0)) return;
  std::uniform_real_distribution<double> shift(-amount, amount);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i]) continue;
    p.x[i] += shift(rng);
    p.y[i] += shift(rng);
    p.z[i] += shift(rng);
  }
}

}  // namespace

std::vector<std::string> outputFiles() {
  return {"summary.json", "state.h5", "state.prev.h5", "series.h5", "trajectory.h5", "trajectory.xdmf"};
}

namespace {

// The watchdog's last good state of a bed beyond integration.last_good_in_memory grains: in the run's folder.
constexpr const char* kLastGoodFile = "last-good.h5";

}  // namespace

struct Runner::Impl {
  scene::Scene scene;
  fs::path out;
  ProgressSink* progress = nullptr;
  RunObserver* follower = nullptr;
  int followerThreads = 0;
  std::unique_ptr<core::Engine> engine;
  std::mt19937_64 rng;
  Stage stage = Stage::Pour;
  std::int64_t stageStep = 0;
  double nextCheckpoint = 0.0;
  std::int64_t settled = 0;
  double kn = 0.0;
  double lightest = 1.0;
  double observerSurface = 0.0;
  std::int64_t observerBins = 0;
  std::unique_ptr<core::BedObserver> observer;
  std::unique_ptr<io::SeriesWriter> series;
  std::unique_ptr<io::TrajectoryWriter> trajectory;
  std::int64_t seriesRows = 0;
  std::int64_t frames = 0;
  bool resumedRunStage = false;
  std::map<std::string, StageReport> reports;
  std::chrono::steady_clock::time_point lastFlush = std::chrono::steady_clock::now();
  std::optional<io::SavedState> lastGood;  // the watchdog's last good state (in memory: a small bed)
  double lastGoodOnDisk = -1.0;            // the time of the one in last-good.h5 (a large bed), -1: none
  double nextGood = 0.0;
  double stageResidual = std::numeric_limits<double>::quiet_NaN();
  double stageThroughput = std::numeric_limits<double>::quiet_NaN();
  ResumePoint resumedFrom;
  std::int64_t checkpointStep = -1;  // the step of the last periodic checkpoint
  double savedTime = -1.0;           // the time and stage of the last checkpoint written (any kind)
  Stage savedStage = Stage::Pour;
  // The stage segment under way (timed()): what a checkpoint adds to its stage's report, so that a run resumed
  // from it reports the whole stage.
  struct Segment {
    bool open = false;
    std::int64_t step = 0;
    double time = 0.0;
    std::chrono::steady_clock::time_point start;
  } segment;

  double dtFor(double stiffness) const {
    return scene.timeStepAt(stiffness, lightest).dt;
  }

  core::EngineConfig configFor(double stiffness, bool floor) const {
    core::EngineConfig c = engineConfigAt(scene, stiffness, lightest);
    c.energyAudit = scene.energyAudit == scene::EnergyAudit::On;
    if (floor) c.floorZ = 0.0;
    return c;
  }

  void setStiffness(double stiffness) {
    kn = stiffness;
    applyStiffness(*engine, scene, stiffness, lightest);
  }

  double thetaOf(Stage s) const {
    if (s == Stage::Pour) return 0.0;
    if (s == Stage::Tilt) return scene.tiltTheta;
    return scene.finalTheta();
  }

  // --- checkpoints -----------------------------------------------------------------------------------
  void checkpoint() {
    requireFolder();
    if (series) series->flush();
    if (trajectory) trajectory->flush();
    io::writeState(out / "state.h5", makeState(false), engine->particles());
    checkpointStep = engine->stepCount();
    noteSaved();
    // The continuing run rebuilds its lists exactly as a run resumed from this file does.
    engine->requestRebuild();
  }

  void noteSaved() {
    savedTime = engine->time();
    savedStage = stage;
  }

  std::string folderName() const { return (out.has_filename() ? out : out.parent_path()).string(); }

  // --- the operating system's refusals ------------------------------------------------------------------
  // The output folder must take files before the first step (a read-only or full disk is named at once)...
  void probeFolder() {
    fs::create_directories(out);
    const fs::path probe = out / ".booming-write-probe";
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw io::SystemError(out, errno, "writing into the output folder");
    const char byte = 0;
    const int error = ::write(fd, &byte, 1) == 1 ? 0 : errno;
    ::close(fd);
    ::unlink(probe.c_str());
    if (error != 0) throw io::SystemError(out, error, "writing into the output folder");
  }

  // ...and still be there (a run writing into a removed folder would write into files nobody can reach).
  void requireFolder() const {
    if (!fs::exists(out)) {
      throw io::SystemError(out, ENOENT, "writing into the output folder",
                            fmt::format("the output folder {} was removed while the run wrote into it", folderName()));
    }
  }

  // A refusal during the run, with what is left and how to go on.
  // A removed folder is named as such whichever write found it gone (the check between steps, or a checkpoint's
  // rename caught in the middle).
  io::SystemError inContext(const io::SystemError& e) const {
    std::string left;
    if (!fs::exists(out)) {
      const std::string removed = fmt::format("the output folder {} was removed while the run wrote into it", folderName());
      const std::string what = e.what();
      const std::string cause = what.find(removed) != std::string::npos ? what : removed + " (" + what + ")";
      return io::SystemError(e.path, e.code, e.doing,
                             fmt::format("the run in {} stopped: {}. Its files are gone with it: run the scene again",
                                         folderName(), cause));
    }
    if (savedTime >= 0.0 && fs::exists(out / "state.h5")) {
      left = fmt::format("The files written so far are left as they were, and readable: {}/state.h5 holds the checkpoint "
                         "at t = {:.4g} sqrt(d/g) ({} stage){}. Once that is cured (free space, or move {} to a disk with "
                         "room), continue with: booming run --resume {} (the folder where it is then)",
                         folderName(), savedTime, savedStage == Stage::Done ? "the end" : "the " + scene::toString(savedStage),
                         seriesRows > 0 ? ", and series.h5 the samples up to it" : "", folderName(), folderName());
    } else {
      left = "No checkpoint was written yet: once that is cured, run the scene again";
    }
    return io::SystemError(e.path, e.code, e.doing, fmt::format("the run in {} stopped: {}. {}", folderName(), e.what(), left));
  }

  // `withParticles` false: the grains left out, for a checkpoint written from the engine's own columns.
  io::SavedState makeState(bool withParticles = true) const {
    io::SavedState s;
    if (withParticles) s.particles = engine->particles();
    s.box = engine->box();
    s.history = engine->history();
    s.step = engine->stepCount();
    s.time = engine->time();
    s.scene = scene::toToml(scene);
    s.strings["stage"] = scene::toString(stage);
    std::ostringstream rngState;
    rngState << rng;
    s.strings["rng"] = rngState.str();
    s.numbers["stage_step"] = static_cast<double>(stageStep);
    s.numbers["kn"] = kn;
    s.numbers["dt"] = engine->config().dt;
    s.numbers["floor"] = engine->config().floorZ ? 1.0 : 0.0;
    s.numbers["settled_checks"] = static_cast<double>(settled);
    s.numbers["next_checkpoint"] = nextCheckpoint;
    s.numbers["series_rows"] = static_cast<double>(seriesRows);
    s.numbers["frames"] = static_cast<double>(frames);
    s.numbers["observer_surface"] = observerSurface;
    s.numbers["observer_bins"] = static_cast<double>(observerBins);
    if (engine->config().energyAudit) {
      const core::EnergyLedger l = engine->energyLedger();
      if (l.settled) {
        s.numbers["ledger_start"] = l.start;
        s.numbers["ledger_gravity"] = l.gravity;
        s.numbers["ledger_parameters"] = l.parameters;
        s.numbers["ledger_damping"] = l.normalDamping;
        s.numbers["ledger_tangential"] = l.tangential;
      }
    }
    std::map<std::string, StageReport> saved = reports;
    if (segment.open) {
      StageReport& r = saved[scene::toString(stage)];
      r.steps += engine->stepCount() - segment.step;
      r.simulatedTime += engine->time() - segment.time;
      r.wallSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - segment.start).count();
      r.kn = kn;
      r.dt = engine->config().dt;
    }
    for (const auto& [name, r] : saved) {
      s.numbers["report_" + name + "_steps"] = static_cast<double>(r.steps);
      s.numbers["report_" + name + "_time"] = r.simulatedTime;
      s.numbers["report_" + name + "_wall"] = r.wallSeconds;
      s.numbers["report_" + name + "_kn"] = r.kn;
      s.numbers["report_" + name + "_dt"] = r.dt;
    }
    return s;
  }

  // --- the watchdog ------------------------------------------------------------------------------------
  // After every chunk of steps: a non-finite state, an overlap beyond integration.max_overlap, or an energy
  // balance off by more than integration.balance_tolerance stops the run, with the cause and the fix, after
  // writing the last good state (kept every sqrt(d/g) of simulated time) as state.h5.
  // `known`: the ledger at this moment, when the caller already has it.
  void watch(const std::optional<core::EnergyLedger>& known = std::nullopt) {
    const bool audit = engine->config().energyAudit;
    const std::optional<core::EnergyLedger> ledger = audit ? (known ? known : engine->energyLedger()) : std::nullopt;
    const double ke = ledger ? ledger->kinetic : engine->translationalKineticEnergy() + engine->rotationalKineticEnergy();
    std::string cause;
    // Only for the messages: the step's resolution of a collision and the bed's depth.
    const auto tcOverDtNow = [&] {
      try {
        return scene.stepFor(engine->config().contact, lightest, engine->config().dt).stepsPerCollision;
      } catch (const core::ParameterError&) {
        return 0.0;
      }
    };
    if (!std::isfinite(ke)) {
      cause = fmt::format("the simulation became non-finite (NaN or Inf) at t = {:.4g} sqrt(d/g) in the {} stage: the time "
                          "step dt = {:.3g} (t_c/dt = {:.3g}) is too coarse for kn = {:g}; use integration.tc_over_dt >= 20 "
                          "(the default is 50)",
                          engine->time(), scene::toString(stage), engine->config().dt, tcOverDtNow(), kn);
    } else if (ledger) {
      const core::EnergyLedger& l = *ledger;
      const double relative = std::abs(l.residual()) / l.scale();
      if (!std::isfinite(l.residual()) || !std::isfinite(l.maxOverlap)) {
        cause = fmt::format("the energy ledger became non-finite at t = {:.4g} sqrt(d/g) in the {} stage: the time step "
                            "dt = {:.3g} (t_c/dt = {:.3g}) is too coarse for kn = {:g}; use integration.tc_over_dt >= 20",
                            engine->time(), scene::toString(stage), engine->config().dt, tcOverDtNow(), kn);
      } else if (l.maxOverlap > scene.maxOverlap) {
        const double layers = std::max(1.0, core::layerCount(engine->particles(), engine->box()));
        cause = fmt::format("an overlap of {:.3g} d at t = {:.4g} sqrt(d/g) in the {} stage exceeds integration.max_overlap = "
                            "{:g} d: kn = {:g} is too soft for this bed (its {:.0f} layers press the deepest contacts by about "
                            "nL / kn = {:.3g} d) or the impacts too fast for it; raise contact.kn (or integration.max_overlap "
                            "if such overlaps are intended)",
                            l.maxOverlap, engine->time(), scene::toString(stage), scene.maxOverlap, kn, layers, layers / kn);
      } else if (l.settled && relative > scene.balanceTolerance) {
        cause = fmt::format("the energy balance no longer closes at t = {:.4g} sqrt(d/g) in the {} stage: its residual is "
                            "{:.3g}% of the energy that flowed and is held (integration.balance_tolerance = {:g}%): the step resolves the "
                            "contacts too coarsely (t_c/dt = {:.3g}); use integration.tc_over_dt >= {:.0f}",
                            engine->time(), scene::toString(stage), 100.0 * relative, 100.0 * scene.balanceTolerance, tcOverDtNow(),
                            std::max(50.0, 2.0 * tcOverDtNow()));
      }
      if (l.settled) {
        stageResidual = l.residual() / l.scale();
        stageThroughput = l.throughput();
      }
    }
    if (!cause.empty()) {
      if (series) series->flush();
      if (trajectory) trajectory->finish();
      std::string saved = " No good state was kept (the run failed before its first sqrt(d/g)).";
      if (lastGood || lastGoodOnDisk >= 0.0) {
        try {
          if (lastGood) {
            io::writeState(out / "state.h5", *lastGood);
          } else {
            io::replaceKeepingPrevious(out / kLastGoodFile, out / "state.h5");
          }
          savedTime = lastGood ? lastGood->time : lastGoodOnDisk;
          saved = fmt::format(" The last good state (t = {:.4g} sqrt(d/g)) is in {}.", savedTime, (out / "state.h5").string());
        } catch (const std::exception& e) {
          // The cause stays the message (and exit code 3); the state's failure is added to it.
          saved = fmt::format(" The last good state could not be kept in {}: {}.", (out / "state.h5").string(), e.what());
        }
      }
      throw WatchdogError(cause + "." + saved);
    }
    if (engine->time() >= nextGood) {
      if (static_cast<std::int64_t>(engine->particles().size()) > scene.lastGoodInMemory) {
        // A large bed's copy would cost ~140 bytes a grain: it lives on disk, written from the engine's columns.
        requireFolder();
        io::writeState(out / kLastGoodFile, makeState(false), engine->particles(), io::Previous::Drop);
        lastGoodOnDisk = engine->time();
      } else {
        lastGood.reset();  // one copy of the state at a time, not the old beside the new while it is made
        lastGood = makeState();
      }
      nextGood = engine->time() + 1.0;
    }
  }

  // The watchdog's last good state of a finished or stopped run is no longer needed (its checkpoint is newer).
  void dropLastGood() {
    lastGood.reset();
    std::error_code ignored;
    if (lastGoodOnDisk >= 0.0) fs::remove(out / kLastGoodFile, ignored);
    lastGoodOnDisk = -1.0;
  }

  void maybeCheckpoint(const std::optional<core::EnergyLedger>& known = std::nullopt) {
    watch(known);
    if (engine->time() + 1e-9 < nextCheckpoint) return;
    const double interval = scene.checkpointInterval;
    nextCheckpoint = (std::floor(engine->time() / interval + 1e-9) + 1.0) * interval;
    checkpoint();
  }

  // --- a stop asked for by a signal (run/stop_request.hpp) ---------------------------------------------
  // Polled between chunks: the state at this chunk boundary is saved with the engine's neighbour list (the
  // resumed run then steps exactly as this one would have), the series and trajectory flushed and closed.
  void stopIfAsked() {
    const int signal = stopSignal();
    if (signal == 0) return;
    requireFolder();
    // A periodic checkpoint at this very step is the one to resume from (the engine rebuilds after it, as the
    // resumed run will).
    if (checkpointStep == engine->stepCount()) stopped(signal);
    io::SavedState s = makeState(false);
    s.neighbours = engine->neighbourList();  // none while a rebuild is pending: the resumed run rebuilds too
    if (series) series->flush();
    if (trajectory) trajectory->flush();
    io::writeState(out / "state.h5", s, engine->particles());
    noteSaved();
    stopped(signal);
  }

  // The checkpoint for this moment is written: closes the files and says what they hold.
  [[noreturn]] void stopped(int signal) {
    dropLastGood();
    series.reset();
    trajectory.reset();
    std::string record;
    if (stage == Stage::Run || seriesRows > 0) {
      record = fmt::format("; series.h5 holds {} samples{}", seriesRows,
                           scene.frameInterval > 0.0 ? fmt::format(" and trajectory.h5 {} frames", frames) : std::string());
    }
    const std::string folder = (out.has_filename() ? out : out.parent_path()).string();
    throw Stopped(signal,
                  fmt::format("{}: stopped at t = {:.4g} sqrt(d/g) in the {} stage and saved in {}: the checkpoint state.h5 "
                              "at this step (and state.prev.h5, the one before it){}",
                              signalName(signal), engine->time(), stage == Stage::Done ? "last" : scene::toString(stage), folder,
                              record),
                  "booming run --resume " + folder);
  }

  // Grains that reached the floor height through a hole in the base join the base.
  void fixFallen() { core::fixFallenGrains(*engine, scene.fixGap); }

  // --- stages ----------------------------------------------------------------------------------------
  StageReport& report(const std::string& name) {
    StageReport& r = reports[name];
    r.name = name;
    return r;
  }

  template <typename Body>
  void timed(Stage which, std::int64_t total, Body body) {
    const std::string name = scene::toString(which);
    const auto start = std::chrono::steady_clock::now();
    const std::int64_t step0 = engine->stepCount();
    const double time0 = engine->time();
    if (progress) progress->beginStage(name, total, static_cast<std::int64_t>(engine->particles().size()));
    if (stageStep == 0) engine->resetEnergyLedger();  // each stage's own balance (a resumed stage continues its own)
    stageResidual = stageThroughput = std::numeric_limits<double>::quiet_NaN();
    segment = {true, step0, time0, start};
    body();
    segment.open = false;
    if (progress) progress->endStage(engine->time());
    StageReport& r = report(name);
    r.steps += engine->stepCount() - step0;
    r.simulatedTime += engine->time() - time0;
    r.wallSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.kn = kn;
    r.dt = engine->config().dt;
    r.grains = static_cast<std::int64_t>(engine->particles().size());
    r.energyResidual = stageResidual;
    r.energyThroughput = stageThroughput;
  }

  void pour() {
    engine->setGravity(core::chuteGravity(0.0));
    const double dt = engine->config().dt;
    const auto total = static_cast<std::int64_t>(std::ceil(scene.pourTime / dt));
    const auto chunk = std::max<std::int64_t>(1, std::llround(kCheckEvery / dt));
    timed(Stage::Pour, total, [&] {
      while (stageStep < total && settled < 2) {
        const std::int64_t n = std::min(chunk, total - stageStep);
        engine->run(n);
        stageStep += n;
        const double mobile = static_cast<double>(std::max<std::size_t>(1, core::mobileCount(engine->particles())));
        const double ke = (engine->translationalKineticEnergy() + engine->rotationalKineticEnergy()) / mobile;
        settled = ke < scene.settleEnergy ? settled + 1 : 0;
        if (progress) progress->update(stageStep, engine->time());
        maybeCheckpoint();
        stopIfAsked();
      }
      core::fixGrainsNearFloor(engine->editParticles(), 0.0, scene.fixGap);
      engine->setFloor(std::nullopt);
    });
  }

  void tilt() {
    engine->setGravity(core::chuteGravity(scene.tiltTheta));
    const double dt = engine->config().dt;
    const auto total = static_cast<std::int64_t>(std::llround(scene.tiltTime / dt));
    const auto chunk = std::max<std::int64_t>(1, std::llround(kCheckEvery / dt));
    timed(Stage::Tilt, total, [&] {
      while (stageStep < total) {
        const std::int64_t n = std::min(chunk, total - stageStep);
        engine->run(n);
        stageStep += n;
        fixFallen();
        if (progress) progress->update(stageStep, engine->time());
        maybeCheckpoint();
        stopIfAsked();
      }
    });
  }

  // At the final theta for ramp.time, so that every run's record starts the same time after the angle
  // was set; when the preparation was softer, kn rises geometrically meanwhile (at most kRampFactor per
  // sub-stage), gamma_n and dt following.
  void ramp() {
    engine->setGravity(core::chuteGravity(scene.finalTheta()));
    const double from = scene.preparationKn();
    const double to = scene.kn;
    if (scene.rampTime <= 0.0) {
      setStiffness(to);
      return;
    }
    const RampPlan plan = planRamp(from, to, scene.rampTime, kCheckEvery);
    const std::int64_t parts = plan.parts;
    const auto knOf = [&](std::int64_t part) { return plan.knOf(part); };
    const auto stepsOf = [&](std::int64_t part) {
      return std::max<std::int64_t>(1, std::llround(plan.time / static_cast<double>(parts) / dtFor(knOf(part))));
    };
    // The progress counts engine steps, not sub-stages: dt shrinks as kn rises, so the later sub-stages take
    // more steps, and a rate of sub-stages per second is no engine's rate.
    std::int64_t totalSteps = 0, doneSteps = 0;
    for (std::int64_t part = 0; part < parts; ++part) {
      totalSteps += stepsOf(part);
      if (part < stageStep) doneSteps += stepsOf(part);
    }
    timed(Stage::Ramp, totalSteps, [&] {
      while (stageStep < parts) {
        setStiffness(knOf(stageStep));
        const std::int64_t n = stepsOf(stageStep);
        engine->run(n);
        doneSteps += n;
        ++stageStep;
        fixFallen();
        if (progress) progress->update(doneSteps, engine->time());
        maybeCheckpoint();
        stopIfAsked();
      }
    });
    setStiffness(to);
  }

  double sampleIntervalFor() const {
    const double layers = std::max(1.0, core::layerCount(engine->particles(), engine->box()));
    return sampleIntervalOf(scene, core::chainModeFrequency(scene.contact(), layers));
  }

  void measure() {
    engine->setGravity(core::chuteGravity(scene.finalTheta()));
    if (kn != scene.kn) setStiffness(scene.kn);
    const double dt = engine->config().dt;
    const auto total = scene.runSteps > 0 ? scene.runSteps : static_cast<std::int64_t>(std::ceil(scene.runTime / dt));
    const auto sampleSteps = std::max<std::int64_t>(1, std::llround(sampleIntervalFor() / dt));
    const std::int64_t frameEvery =
        scene.frameInterval > 0.0
            ? std::max<std::int64_t>(1, std::llround(scene.frameInterval / (static_cast<double>(sampleSteps) * dt)))
            : 0;
    if (!resumedRunStage) {
      observer = std::make_unique<core::BedObserver>(engine->particles(), scene.layerWidth);
      observerSurface = observer->surface();
      observerBins = static_cast<std::int64_t>(observer->layers());
      seriesRows = 0;
      frames = 0;
    } else {
      observer = std::make_unique<core::BedObserver>(static_cast<std::size_t>(observerBins), scene.layerWidth,
                                                     observerSurface);
    }
    observer->setCellArea(engine->box().lx * engine->box().ly);
    const std::int64_t stride = observerStrideOf(scene, *engine, lightest, sampleSteps);
    observer->setStride(stride);
    series = std::make_unique<io::SeriesWriter>(out / "series.h5", observer->layers(), scene.layerWidth,
                                                resumedRunStage, static_cast<std::size_t>(seriesRows));
    if (frameEvery > 0) {
      trajectory = std::make_unique<io::TrajectoryWriter>(out / "trajectory.h5", engine->particles(), engine->box(),
                                                          resumedRunStage, static_cast<std::size_t>(frames));
    }
    if (followerThreads > 0) engine->setThreads(followerThreads);
    timed(Stage::Run, total, [&] {
      while (stageStep < total) {
        const std::int64_t n = std::min(sampleSteps, total - stageStep);
        engine->run(n, stride, [&](const core::Engine& e) { observer->accumulate(e); });
        stageStep += n;
        core::BedSample row = observer->take();
        std::optional<core::EnergyLedger> ledger;
        if (engine->config().energyAudit) {
          ledger = engine->energyLedger();
          const core::EnergyLedger& l = *ledger;
          row.energyGravity = l.gravity;
          row.energyParameters = l.parameters;
          row.energyKinetic = l.kinetic;
          row.energyElastic = l.normalElastic;
          row.energyDamping = l.normalDamping;
          row.energyTangential = l.tangential;
          row.energyResidual = l.residual();
        }
        series->append(engine->stepCount(), engine->time(), row);
        if (follower) follower->sample(engine->time(), row);
        ++seriesRows;
        if (trajectory && seriesRows % frameEvery == 0) {
          trajectory->append(engine->stepCount(), engine->time(), engine->particles());
          if (follower) follower->frame(engine->time(), engine->particles(), engine->box());
          ++frames;
        }
        fixFallen();
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - lastFlush).count() > kFlushSeconds) {
          requireFolder();
          series->flush();
          if (trajectory) trajectory->flush();
          lastFlush = now;
        }
        if (progress) progress->update(stageStep, engine->time());
        maybeCheckpoint(ledger);
        stopIfAsked();
      }
    });
    if (followerThreads > 0) engine->setThreads(static_cast<int>(scene.threads));
  }

  RunResult runAll() {
    probeFolder();
    while (stage != Stage::Done) {
      if (stage == Stage::Pour) pour();
      if (stage == Stage::Tilt) tilt();
      if (stage == Stage::Ramp) ramp();
      if (stage == Stage::Run) measure();
      stage = nextStage(stage);
      stageStep = 0;
      settled = 0;
      resumedRunStage = false;
      checkpoint();
      if (stage != Stage::Done && stopSignal() != 0) stopped(stopSignal());  // this stage-end checkpoint is the one to resume
    }
    if (series) series->flush();
    if (trajectory) trajectory->finish();
    series.reset();
    trajectory.reset();
    dropLastGood();
    RunResult result;
    for (const Stage st : kStages) {
      if (reports.count(scene::toString(st))) result.stages.push_back(reports.at(scene::toString(st)));
    }
    result.grains = static_cast<std::int64_t>(engine->particles().size());
    result.mobile = static_cast<std::int64_t>(core::mobileCount(engine->particles()));
    result.layers = core::layerCount(engine->particles(), engine->box());
    result.chainFrequency = core::chainModeFrequency(scene.contact(), std::max(1.0, result.layers));
    result.sampleInterval = sampleIntervalFor();
    result.samples = seriesRows;
    result.frames = frames;
    for (const auto& r : result.stages) result.wallSeconds += r.wallSeconds;
    result.rebuilds = static_cast<std::int64_t>(engine->stats().rebuilds);
    writeSummary(result);
    return result;
  }

  void writeSummary(const RunResult& r) const {
    io::Json stages = io::Json::array();
    double grainSteps = 0.0;
    for (const auto& s : r.stages) {
      const double gs = static_cast<double>(s.steps) * static_cast<double>(s.grains);
      grainSteps += gs;
      stages.push_back({{"name", s.name},
                        {"steps", s.steps},
                        {"simulated_time", io::number(s.simulatedTime)},
                        {"wall_seconds", io::fixed(s.wallSeconds, 3)},
                        {"grain_steps_per_second", io::scientific(s.wallSeconds > 0 ? gs / s.wallSeconds : 0.0, 4)},
                        {"kn", io::number(s.kn)},
                        {"dt", io::number(s.dt)},
                        {"energy_residual", io::scientific(s.energyResidual, 3)},
                        {"energy_throughput", io::significant(s.energyThroughput, 6)}});
    }
    io::Json outputs = io::Json::array();
    for (const auto& f : outputFiles()) {
      if (f == "summary.json" || fs::exists(out / f)) outputs.push_back(f);
    }
    io::Json j;
    j["scene_name"] = scene.name;
    j["grains"] = r.grains;
    j["mobile"] = r.mobile;
    j["layers"] = io::fixed(r.layers, 4);
    j["final_theta_deg"] = io::number(scene.finalTheta());
    j["kn"] = io::number(scene.kn);
    j["chain_mode_frequency"] = io::fixed(r.chainFrequency, 6);
    j["bed_surface"] = io::fixed(observerSurface, 4);
    j["bed_surface_over_layers"] = io::fixed(r.layers > 0 ? observerSurface / r.layers : 0.0, 4);
    j["sample_interval"] = io::significant(r.sampleInterval, 6);
    j["samples"] = r.samples;
    j["frames"] = r.frames;
    j["steps"] = engine->stepCount();
    j["time"] = io::number(engine->time());
    j["threads"] = scene.threads;
    j["rebuilds"] = r.rebuilds;
    j["wall_seconds"] = io::fixed(r.wallSeconds, 3);
    j["grain_steps_per_second"] = io::scientific(r.wallSeconds > 0 ? grainSteps / r.wallSeconds : 0.0, 4);
    j["stages"] = std::move(stages);
    j["outputs"] = std::move(outputs);
    j["units"] = {{"length", "d"}, {"time", "sqrt(d/g)"}, {"mass", "m"}, {"stiffness", "mg/d"}};
    j["scene"] = scene::toToml(scene);
    io::writeJsonAtomically(out / "summary.json", j);
  }
};

Runner::Runner(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}

Runner::Runner(scene::Scene scene, fs::path outDir, ProgressSink* progress) : m_impl(std::make_unique<Impl>()) {
  Impl& m = *m_impl;
  m.scene = std::move(scene);
  m.out = std::move(outDir);
  m.progress = progress;
  m.rng.seed(static_cast<std::uint64_t>(m.scene.seed));
  m.nextCheckpoint = m.scene.checkpointInterval;
  const scene::Scene& s = m.scene;
  switch (s.startFrom()) {
    case scene::StartFrom::Pour: {
      core::PourSpec spec;
      spec.lx = s.lx;
      spec.ly = s.ly;
      spec.count = static_cast<std::size_t>(s.count);
      spec.sigma = s.sigma;
      spec.spacing = s.spacing;
      core::Box box;
      core::Particles particles = core::makePourLattice(spec, m.rng, box);
      m.lightest = core::lightestMass(particles);
      m.kn = s.preparationKn();
      m.engine = std::make_unique<core::Engine>(std::move(particles), box, m.configFor(m.kn, true));
      m.stage = Stage::Pour;
      break;
    }
    case scene::StartFrom::LammpsData: {
      io::LammpsData data = io::readLammpsData(s.file, {static_cast<int>(s.fixedType)});
      jitter(data.particles, s.jitter, m.rng);
      m.lightest = core::lightestMass(data.particles);
      m.stage = s.startStage().value_or(Stage::Run);
      m.kn = m.stage == Stage::Run ? s.kn : s.preparationKn();
      m.engine = std::make_unique<core::Engine>(std::move(data.particles), data.box, m.configFor(m.kn, m.stage == Stage::Pour));
      break;
    }
    case scene::StartFrom::State: {
      io::SavedState saved = io::readState(s.file);
      jitter(saved.particles, s.jitter, m.rng);  // an ensemble member from one state (its history kept)
      m.lightest = core::lightestMass(saved.particles);
      Stage savedStage = saved.strings.count("stage") ? scene::parseStage(saved.strings.at("stage")) : Stage::Run;
      if (savedStage == Stage::Done) savedStage = Stage::Run;
      m.stage = s.startStage().value_or(savedStage);
      m.kn = m.stage == Stage::Run ? s.kn : s.preparationKn();
      m.engine = std::make_unique<core::Engine>(saved.particles, saved.box, m.configFor(m.kn, m.stage == Stage::Pour));
      // A new run from a saved state: the stage starts afresh at the state's clock.
      m.engine->restoreState(std::move(saved.particles), saved.history, saved.step, saved.time);
      m.engine->setContact(s.contactAt(m.kn));
      m.nextCheckpoint = (std::floor(saved.time / s.checkpointInterval) + 1.0) * s.checkpointInterval;
      break;
    }
  }
}

namespace {

// The checkpoint a resume starts from: state.h5, or, when it is damaged, state.prev.h5 (the damaged one is
// moved aside, never read again nor overwritten).
io::SavedState readCheckpoint(const fs::path& outDir, ResumePoint& from) {
  const fs::path latest = outDir / "state.h5";
  const fs::path previous = io::previousCheckpoint(latest);
  if (!fs::exists(latest) && fs::exists(previous)) {
    from.file = previous;
    from.note = fmt::format("{} is missing", latest.string());
    return io::readState(previous);
  }
  try {
    from.file = latest;
    return io::readState(latest);
  } catch (const io::DamagedFileError& e) {
    if (!fs::exists(previous)) {
      throw io::DamagedFileError(latest, e.problem,
                                 fmt::format("there is no earlier checkpoint ({}) to resume from: run the scene again "
                                             "(booming run SCENE -o {} --force)",
                                             previous.filename().string(), outDir.string()));
    }
    io::SavedState saved;
    try {
      saved = io::readState(previous);
    } catch (const io::DamagedFileError& p) {
      throw io::DamagedFileError(latest, fmt::format("{}; so is {} ({})", e.problem, previous.string(), p.problem),
                                 fmt::format("nothing is left to resume from: run the scene again (booming run SCENE -o {} "
                                             "--force)",
                                             outDir.string()));
    }
    fs::path aside = outDir / "state.damaged.h5";
    for (int k = 2; fs::exists(aside); ++k) aside = outDir / fmt::format("state.damaged-{}.h5", k);
    io::renameFile(latest, aside);
    from.file = previous;
    from.note = fmt::format("{} is damaged ({}); it was moved to {}", latest.string(), e.problem, aside.string());
    return saved;
  }
}

}  // namespace

std::unique_ptr<Runner> Runner::resume(const fs::path& outDir, ProgressSink* progress, std::int64_t threads) {
  ResumePoint from;
  io::SavedState saved = readCheckpoint(outDir, from);
  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  from.time = saved.time;
  from.stage = saved.strings.count("stage") ? scene::parseStage(saved.strings.at("stage")) : Stage::Run;
  m.resumedFrom = from;
  m.savedTime = from.time;
  m.savedStage = from.stage;
  m.scene = scene::parseScene(saved.scene, from.file.string() + " (saved scene)");
  if (threads > 0) m.scene.threads = threads;
  m.out = outDir;
  m.progress = progress;
  std::istringstream rngState(saved.strings["rng"]);
  rngState >> m.rng;
  // A state without a stage (none that booming writes) has nothing left to run.
  m.stage = saved.strings.count("stage") ? from.stage : Stage::Done;
  auto number = [&](const std::string& key) { return saved.numbers.count(key) ? saved.numbers.at(key) : 0.0; };
  m.stageStep = static_cast<std::int64_t>(number("stage_step"));
  m.kn = number("kn");
  m.settled = static_cast<std::int64_t>(number("settled_checks"));
  m.nextCheckpoint = number("next_checkpoint");
  m.seriesRows = static_cast<std::int64_t>(number("series_rows"));
  m.frames = static_cast<std::int64_t>(number("frames"));
  m.observerSurface = number("observer_surface");
  m.observerBins = static_cast<std::int64_t>(number("observer_bins"));
  m.resumedRunStage = m.stage == Stage::Run && m.stageStep > 0;
  for (const Stage st : kStages) {
    const std::string name = scene::toString(st);
    if (!saved.numbers.count("report_" + name + "_steps")) continue;
    StageReport& r = m.report(name);
    r.steps = static_cast<std::int64_t>(number("report_" + name + "_steps"));
    r.simulatedTime = number("report_" + name + "_time");
    r.wallSeconds = number("report_" + name + "_wall");
    r.kn = number("report_" + name + "_kn");
    r.dt = number("report_" + name + "_dt");
    r.grains = static_cast<std::int64_t>(saved.particles.size());
  }
  m.lightest = core::lightestMass(saved.particles);
  core::EngineConfig config = m.configFor(m.kn, number("floor") > 0.5);
  config.dt = number("dt");
  config.gravity = core::chuteGravity(m.thetaOf(m.stage));
  m.engine = std::make_unique<core::Engine>(saved.particles, saved.box, config);
  // A checkpoint taken where a run stopped carries its neighbour list: the run continues with it.
  m.engine->restoreState(std::move(saved.particles), saved.history, saved.step, saved.time,
                         saved.neighbours ? &*saved.neighbours : nullptr);
  if (saved.numbers.count("ledger_gravity")) {
    core::EnergyLedger l;
    l.start = number("ledger_start");
    l.gravity = number("ledger_gravity");
    l.parameters = number("ledger_parameters");
    l.normalDamping = number("ledger_damping");
    l.tangential = number("ledger_tangential");
    m.engine->restoreEnergyLedger(l);
  }
  return std::unique_ptr<Runner>(new Runner(std::move(impl)));
}

Runner::~Runner() = default;

RunResult Runner::run() {
  try {
    return m_impl->runAll();
  } catch (const io::SystemError& e) {
    throw m_impl->inContext(e);
  } catch (const fs::filesystem_error& e) {
    const fs::path where = e.path1().empty() ? m_impl->out : e.path1();
    throw m_impl->inContext(io::SystemError(where, e.code().value(), "", e.what()));
  }
}

const scene::Scene& Runner::scene() const { return m_impl->scene; }

const ResumePoint& Runner::resumedFrom() const { return m_impl->resumedFrom; }

void Runner::setObserver(RunObserver* observer, int runStageThreads) {
  m_impl->follower = observer;
  m_impl->followerThreads = runStageThreads;
}

}  // namespace booming::run

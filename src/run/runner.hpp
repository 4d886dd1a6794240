#pragma once
// Runs a scene through the paper's protocol, as stages, and writes its outputs:
//   pour  grains fall at theta = 0 onto a flat frictionless floor (z = 0) until settled; the grains whose gap
//         to the floor is below pour.fix_gap become the fixed rough base; the floor is removed
//   tilt  flow at tilt.theta (about 30 degrees) for tilt.time, which erases the initial state
//   ramp  ramp.time at the final theta, while kn rises geometrically from pour.kn to contact.kn (gamma_n
//         and dt following); with no softer preparation it only lets the bed adjust to the final angle
//   run   the measured run at the final theta: series.h5 (and trajectory.h5 when frames are asked for)
// Throughout, grains that reach the floor height through a hole in the base are fixed by the same rule.
// state.h5 is checkpointed periodically and at every stage end; a run resumes from it exactly.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/observables.hpp"
#include "core/engine.hpp"
#include "scene/scene.hpp"

namespace booming::run {

// Receives the progress of each stage (for a progress bar).
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  virtual void beginStage(const std::string& stage, std::int64_t totalSteps, std::int64_t grains) = 0;
  virtual void update(std::int64_t stageSteps, double time) = 0;
  virtual void endStage(double time) = 0;
};

// Sees the measured run as it is written (on the simulation thread: copy what must outlive the call).
// This is how a live consumer (a video pipeline, an explorer) follows a run without reading its files.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // One row of series.h5 at `time` (sqrt(d/g)).
  virtual void sample(double time, const core::BedSample& row) = 0;
  // One frame of trajectory.h5 at `time`.
  virtual void frame(double time, const core::Particles& particles, const core::Box& box) = 0;
};

struct StageReport {
  std::string name;
  std::int64_t steps = 0;
  double simulatedTime = 0.0;  // sqrt(d/g)
  double wallSeconds = 0.0;
  double kn = 0.0;             // at the stage's end, mg/d
  double dt = 0.0;             // at the stage's end, sqrt(d/g)
  std::int64_t grains = 0;
  // The stage's energy balance (integration.energy_audit): residual over the energy that flowed, and that
  // energy (m g d, all grains); NaN without the audit.
  double energyResidual = std::numeric_limits<double>::quiet_NaN();
  double energyThroughput = std::numeric_limits<double>::quiet_NaN();
};

// The watchdog stopped the run: the message names the cause and the fix; state.h5 holds the last good state.
struct WatchdogError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunResult {
  std::vector<StageReport> stages;
  std::int64_t grains = 0;
  std::int64_t mobile = 0;
  double layers = 0.0;           // nL = N_mobile / (Lx Ly)
  double chainFrequency = 0.0;   // sqrt(kn) / (4 nL), cycles per sqrt(d/g)
  double sampleInterval = 0.0;   // sqrt(d/g)
  std::int64_t samples = 0;
  std::int64_t frames = 0;
  double wallSeconds = 0.0;
  std::int64_t rebuilds = 0;
};

// Where a resumed run started: the checkpoint read, its time and stage, and why it is not state.h5.
struct ResumePoint {
  std::filesystem::path file;
  double time = 0.0;   // sqrt(d/g)
  scene::Stage stage = scene::Stage::Run;
  std::string note;    // empty, or why the earlier checkpoint (state.prev.h5) was taken
};

class Runner {
 public:
  // A new run of `scene` into `outDir` (which must be free of a previous result: the caller checks).
  Runner(scene::Scene scene, std::filesystem::path outDir, ProgressSink* progress);
  // Continues the run whose checkpoint is outDir/state.h5, or outDir/state.prev.h5 (one checkpoint earlier)
  // when state.h5 is damaged (it is then moved to state.damaged.h5). Throws io::DamagedFileError when neither
  // reads, io::FormatError when there is none.
  static std::unique_ptr<Runner> resume(const std::filesystem::path& outDir, ProgressSink* progress,
                                        std::int64_t threads = 0);
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  // Runs every remaining stage, writes summary.json, and returns what was done. Throws run::Stopped after a
  // stop signal (the checkpoint written), WatchdogError, and io::SystemError when the operating system
  // refuses (no space, no permission, the folder removed), saying what the folder still holds and how to go on.
  RunResult run();
  const scene::Scene& scene() const;
  // After resume(): the checkpoint it started from.
  const ResumePoint& resumedFrom() const;
  // Follows the run stage (not owned; null: none). Set before run(). runStageThreads > 0 runs the engine
  // with that many threads during the run stage (a live consumer on the other cores), the same results.
  void setObserver(RunObserver* observer, int runStageThreads = 0);

 private:
  struct Impl;
  explicit Runner(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> m_impl;
};

// The files a run writes into its folder (for --force and for the CLI's checks).
std::vector<std::string> outputFiles();

}  // namespace booming::run

#pragma once
// A live run: the explorer's engine on a thread of its own. A scene's bed, prepared once by the protocol
// (the runner's pour, tilt and ramp stages; cached in a folder so the next start is immediate), then run for
// as long as it is watched, steered by commands between chunks of steps: play, pause, step, speed, theta (the
// chute re-tilts at once) and kn (reached by the protocol's ramp, run/ramp.hpp, at a rate of at most a factor
// 1.25 per 0.25 sqrt(d/g): never a sudden jump). The watcher takes snapshots (the grains as floats, the series
// rows since the last snapshot); it never touches the engine. A preparation stopped by a signal
// (run/stop_request.hpp) is continued by the next start with the same scene. No rendering, UI or encoder here.
#include <chrono>
#include <condition_variable>
#include <exception>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "analysis/band_pass.hpp"
#include "core/engine.hpp"
#include "core/observables.hpp"
#include "run/ramp.hpp"
#include "scene/scene.hpp"

namespace booming::run {

struct LiveCommand {
  enum class Kind { Play, Pause, Step, Speed, Theta, Stiffness, ModeCentre } kind = Kind::Play;
  // Step: sampling intervals to advance; Speed: sqrt(d/g) per wall second (0: as fast as it goes); Theta:
  // degrees; Stiffness: the kn to ramp to (mg/d); ModeCentre: the mode filter's centre (sqrt(g/d))
  double value = 0.0;
};

// The bed as the UI sees it.
struct LiveSnapshot {
  std::uint64_t sequence = 0;  // grows with every new snapshot
  double time = 0.0;           // sqrt(d/g)
  double theta = 0.0;          // degrees
  double kn = 0.0;             // now (mg/d)
  double targetKn = 0.0;       // where the ramp goes
  double dt = 0.0;
  double rate = 0.0;           // simulated sqrt(d/g) per wall second, recently
  bool playing = true;
  std::vector<float> x, v;     // wrapped positions, velocities: 3 per grain
  std::vector<std::uint8_t> fixed;
  // Each grain's vz band-passed at every series row (causal, 2nd order, bandwidth 0.3 of the centre): the
  // mode filter's colours.
  std::vector<float> vzMode;
  double modeCentre = 0.0;
  // Rows of the bed's series since the previous snapshot taken (time, mean vz, KE per mobile grain).
  std::vector<double> rowTime, rowVz, rowKe;
};

// What the thread is doing: preparing (with the stage and its fraction), running, or failed.
struct LiveStatus {
  bool ready = false;
  std::string phase = "starting";
  double fraction = 0.0;
  std::string error;
  std::exception_ptr failure;  // the exception itself (the CLI's exit code follows its type)
};

// What a live view steers and reads: a LiveRun, or a test's stand-in. The bed's constants are valid once
// status() says ready.
class LiveBed {
 public:
  virtual ~LiveBed() = default;
  virtual void send(const LiveCommand& command) = 0;
  // The newest snapshot when it is newer than `into` (rows accumulate across calls that return false).
  virtual bool take(LiveSnapshot& into) = 0;
  virtual LiveStatus status() const = 0;
  // Lockstep (scripted demos): the bed stops at this simulated time until it is raised (inf: free run).
  virtual void setLimit(double time) = 0;
  virtual const scene::Scene& scene() const = 0;
  virtual core::Box box() const = 0;
  virtual std::vector<double> radius() const = 0;  // in id order, as the snapshots' grains
  virtual double chainFrequency() const = 0;       // the chain model's mode frequency of the bed, sqrt(g/d)
  virtual double sampleInterval() const = 0;       // sqrt(d/g) between series rows
  virtual double layers() const = 0;
};

class LiveRun : public LiveBed {
 public:
  // `prepared`: the folder of the cached preparation (created; replaced when its scene differs).
  LiveRun(scene::Scene scene, std::filesystem::path prepared, int threads);
  ~LiveRun() override;
  LiveRun(const LiveRun&) = delete;
  LiveRun& operator=(const LiveRun&) = delete;

  void send(const LiveCommand& command) override;
  bool take(LiveSnapshot& into) override;
  LiveStatus status() const override;
  void setLimit(double time) override;
  // Stops the thread once its chunk of steps is done (idempotent); the engine is then still there to save.
  void stop();
  // After stop(): the bed as it is now, written as a state.h5 that a scene can start from (start.from =
  // "state"), with the theta and kn it has now (liveTheta(), liveKn()).
  void save(const std::filesystem::path& file) const;
  double liveTheta() const;  // degrees, after stop()
  double liveKn() const;     // mg/d, after stop()
  const scene::Scene& scene() const override { return m_scene; }
  core::Box box() const override;
  std::vector<double> radius() const override;
  double chainFrequency() const override;
  double sampleInterval() const override;
  double layers() const override;

 private:
  void main();
  void loop();
  // Applies the commands queued; false when the thread is to quit. `idle`: nothing to run now.
  bool applyCommands(bool& idle);
  void advance(std::vector<float>& vz);  // one sampling interval
  void prepare();
  void setStiffness(double kn);
  void publish();
  std::size_t rankOf(std::int64_t id) const;  // a grain's place in id order

  scene::Scene m_scene;
  std::filesystem::path m_prepared;
  int m_threads;
  double m_lightest = 1.0;
  double m_chain = 0.0, m_sample = 0.0, m_layers = 0.0;
  std::unique_ptr<core::Engine> m_engine;  // owned by the thread once started
  std::unique_ptr<core::BedObserver> m_observer;
  analysis::BandPassBank m_bank;
  std::vector<float> m_vzMode;  // in id order
  std::vector<std::int64_t> m_ids;  // sorted
  std::vector<double> m_radius;     // in id order
  core::Box m_box;
  double m_centre = 0.0;
  double m_kn = 0.0, m_targetKn = 0.0, m_theta = 0.0, m_rate = 0.0;
  RampPlan m_ramp;  // towards m_targetKn, from the kn at the last Stiffness command
  std::int64_t m_rampPart = 0;
  std::chrono::steady_clock::time_point m_lastPublish, m_paceFrom;  // the pace counts from m_paceTime then
  double m_paceTime = 0.0;
  bool m_playing = true;
  double m_speed = 0.0;
  std::int64_t m_stepBudget = 0;
  std::vector<double> m_rowTime, m_rowVz, m_rowKe;  // since the last publish (thread's own)

  mutable std::mutex m_mutex;
  std::condition_variable m_wake;
  std::vector<LiveCommand> m_commands;
  LiveSnapshot m_latest;  // guarded
  LiveStatus m_status;    // guarded
  double m_limit = std::numeric_limits<double>::infinity();
  bool m_quit = false;
  std::thread m_thread;
};

}  // namespace booming::run

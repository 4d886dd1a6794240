#pragma once
// The explorer's simulation thread: a scene's bed, prepared once by the protocol (pour, tilt, ramp; cached
// in a folder so the next start is immediate), then run for as long as the explorer lives, steered by
// commands between chunks of steps: play, pause, step, speed, theta (the chute re-tilts at once) and kn
// (reached by the protocol's geometric ramp, at most a factor 1.25 per 0.25 sqrt(d/g), gamma_n and dt
// following: never a sudden jump). The UI thread takes snapshots (the grains as floats, the series rows since
// the last snapshot); it never touches the engine. A preparation stopped by a signal (run/stop_request.hpp)
// is continued by the next start with the same scene. No rendering, UI or encoder here.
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
#include "scene/scene.hpp"

namespace booming::app {

struct SimCommand {
  enum class Kind { Play, Pause, Step, Speed, Theta, Stiffness, ModeCentre } kind = Kind::Play;
  // Step: sampling intervals to advance; Speed: sqrt(d/g) per wall second (0: as fast as it goes); Theta:
  // degrees; Stiffness: the kn to ramp to (mg/d); ModeCentre: the mode filter's centre (sqrt(g/d))
  double value = 0.0;
};

// The bed as the UI sees it.
struct SimSnapshot {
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
struct SimStatus {
  bool ready = false;
  std::string phase = "starting";
  double fraction = 0.0;
  std::string error;
  std::exception_ptr failure;  // the exception itself (the CLI's exit code follows its type)
};

class Simulation {
 public:
  // `prepared`: the folder of the cached preparation (created; replaced when its scene differs).
  Simulation(scene::Scene scene, std::filesystem::path prepared, int threads);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void send(const SimCommand& command);
  // The newest snapshot when it is newer than `into` (rows accumulate across calls that return false).
  bool take(SimSnapshot& into);
  SimStatus status() const;
  // Lockstep (scripted demos): the thread stops at this simulated time until it is raised (inf: free run).
  void setLimit(double time);
  // Stops the thread once its chunk of steps is done (idempotent); the engine is then still there to save.
  void stop();
  // After stop(): the bed as it is now, written as a state.h5 that a scene can start from (start.from =
  // "state"), with the theta and kn it has now (liveTheta(), liveKn()).
  void save(const std::filesystem::path& file) const;
  double liveTheta() const;  // degrees, after stop()
  double liveKn() const;     // mg/d, after stop()
  // Valid once ready.
  const scene::Scene& scene() const { return m_scene; }
  core::Box box() const;
  std::vector<double> radius() const;  // in id order, as the snapshots' grains
  double chainFrequency() const;  // the chain model's mode frequency of the bed, sqrt(g/d)
  double sampleInterval() const;  // sqrt(d/g) between series rows
  double layers() const;

 private:
  void main();
  void loop();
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
  bool m_playing = true;
  double m_speed = 0.0;
  std::int64_t m_stepBudget = 0;
  std::vector<double> m_rowTime, m_rowVz, m_rowKe;  // since the last publish (thread's own)

  mutable std::mutex m_mutex;
  std::condition_variable m_wake;
  std::vector<SimCommand> m_commands;
  SimSnapshot m_latest;  // guarded
  SimStatus m_status;    // guarded
  double m_limit = std::numeric_limits<double>::infinity();
  bool m_quit = false;
  std::thread m_thread;
};

}  // namespace booming::app

#include "run/live_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/protocol.hpp"
#include "io/h5md.hpp"
#include "run/runner.hpp"
#include "run/stop_request.hpp"

namespace booming::run {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// kn follows a command at most this fast: a factor kSteerFactor per kSteerEvery sqrt(d/g), in the protocol's
// ramp of sub-stages of one sampling interval.
constexpr double kSteerFactor = 1.25;
constexpr double kSteerEvery = 0.25;  // sqrt(d/g)
constexpr double kModeBand = 0.3;     // the mode filter's bandwidth, relative to its centre
constexpr double kPublishSeconds = 1.0 / 60.0;

// The preparation's progress, shown by the UI while the bed is made.
class StatusSink : public run::ProgressSink {
 public:
  StatusSink(std::mutex& mutex, LiveStatus& status) : m_mutex(mutex), m_status(status) {}
  void setNote(const std::string& note) { m_note = note; }
  void beginStage(const std::string& stage, std::int64_t totalSteps, std::int64_t) override {
    const std::lock_guard lock(m_mutex);
    m_status.phase = "preparing the bed" + m_note + ": " + stage;
    m_status.fraction = 0.0;
    m_total = std::max<std::int64_t>(1, totalSteps);
  }
  void update(std::int64_t stageSteps, double) override {
    const std::lock_guard lock(m_mutex);
    m_status.fraction = static_cast<double>(stageSteps) / static_cast<double>(m_total);
  }
  void endStage(double) override {}

 private:
  std::mutex& m_mutex;
  LiveStatus& m_status;
  std::string m_note;
  std::int64_t m_total = 1;
};

}  // namespace

LiveRun::LiveRun(scene::Scene scene, fs::path prepared, int threads)
    : m_scene(std::move(scene)), m_prepared(std::move(prepared)), m_threads(threads) {
  m_thread = std::thread([this] { main(); });
}

LiveRun::~LiveRun() { stop(); }

void LiveRun::stop() {
  {
    const std::lock_guard lock(m_mutex);
    m_quit = true;
  }
  m_wake.notify_all();
  if (m_thread.joinable()) m_thread.join();
}

void LiveRun::save(const fs::path& file) const {
  if (m_thread.joinable()) throw std::logic_error("LiveRun::save needs the thread stopped (stop())");
  if (!m_engine) throw std::logic_error("LiveRun::save: the bed was never prepared");
  io::SavedState s;
  s.particles = m_engine->particles();
  s.box = m_engine->box();
  s.history = m_engine->history();
  s.step = m_engine->stepCount();
  s.time = m_engine->time();
  s.scene = scene::toToml(m_scene);
  s.strings["stage"] = "done";  // a scene starting from it (start.from = "state") runs its run stage
  s.numbers["kn"] = m_kn;
  s.numbers["theta"] = m_theta;
  s.numbers["dt"] = m_engine->config().dt;
  io::writeState(file, s);
}

double LiveRun::liveTheta() const { return m_theta; }
double LiveRun::liveKn() const { return m_kn; }

void LiveRun::send(const LiveCommand& command) {
  {
    const std::lock_guard lock(m_mutex);
    m_commands.push_back(command);
  }
  m_wake.notify_all();
}

bool LiveRun::take(LiveSnapshot& into) {
  const std::lock_guard lock(m_mutex);
  if (m_latest.sequence == into.sequence) return false;
  // The rows published since the last take go with it (once); the grains are copied.
  std::vector<double> time = std::move(m_latest.rowTime), vz = std::move(m_latest.rowVz), ke = std::move(m_latest.rowKe);
  m_latest.rowTime.clear();
  m_latest.rowVz.clear();
  m_latest.rowKe.clear();
  into = m_latest;
  into.rowTime = std::move(time);
  into.rowVz = std::move(vz);
  into.rowKe = std::move(ke);
  return true;
}

LiveStatus LiveRun::status() const {
  const std::lock_guard lock(m_mutex);
  return m_status;
}

void LiveRun::setLimit(double time) {
  {
    const std::lock_guard lock(m_mutex);
    m_limit = time;
  }
  m_wake.notify_all();
}

core::Box LiveRun::box() const { return m_box; }
std::vector<double> LiveRun::radius() const { return m_radius; }

std::size_t LiveRun::rankOf(std::int64_t id) const {
  return static_cast<std::size_t>(std::lower_bound(m_ids.begin(), m_ids.end(), id) - m_ids.begin());
}
double LiveRun::chainFrequency() const { return m_chain; }
double LiveRun::sampleInterval() const { return m_sample; }
double LiveRun::layers() const { return m_layers; }

void LiveRun::prepare() {
  scene::Scene prep = m_scene;
  prep.runSteps = 1;
  prep.frameInterval = 0.0;
  prep.energyAudit = scene::EnergyAudit::Off;
  if (m_threads > 0) prep.threads = m_threads;
  const fs::path state = m_prepared / "state.h5";
  bool cached = false;
  bool unfinished = false;  // this scene's preparation, stopped by a signal (or killed) at a checkpoint
  std::string damaged;      // the cache is the explorer's own: a damaged one is prepared again, and said so
  if (fs::exists(state)) {
    try {
      const io::SavedState saved = io::readState(state);
      scene::Scene again = prep;
      again.threads = scene::parseScene(saved.scene, state.string()).threads;
      const bool same = saved.scene == scene::toToml(again);
      const bool done = saved.strings.count("stage") && saved.strings.at("stage") == "done";
      cached = same && done;
      unfinished = same && !done;
    } catch (const io::DamagedFileError& e) {
      damaged = " (the cached one was damaged: " + e.problem + ")";
    } catch (const std::exception&) {
      cached = false;
    }
  }
  if (!cached) {
    StatusSink sink(m_mutex, m_status);
    try {
      if (unfinished) {
        auto runner = run::Runner::resume(m_prepared, &sink, prep.threads);
        sink.setNote(fmt::format(" (continued from t = {:.4g})", runner->resumedFrom().time));
        runner->run();
      } else {
        fs::remove_all(m_prepared);  // the explorer's own cache: a different scene's preparation
        sink.setNote(damaged);
        run::Runner runner(prep, m_prepared, &sink);
        runner.run();
      }
    } catch (const run::Stopped& stop) {
      throw run::Stopped(stop.signal, stop.saved + " (the explorer's preparation of the bed)",
                         "booming explore with the same scene and options (the preparation continues from it)");
    }
  }
  io::SavedState saved = io::readState(state);
  m_lightest = core::lightestMass(saved.particles);
  m_kn = m_targetKn = m_scene.kn;
  m_theta = m_scene.finalTheta();
  core::EngineConfig config = engineConfigAt(m_scene, m_kn, m_lightest);
  if (m_threads > 0) config.threads = m_threads;
  config.gravity = core::chuteGravity(m_theta);
  auto engine = std::make_unique<core::Engine>(saved.particles, saved.box, config);
  engine->restoreState(std::move(saved.particles), saved.history, saved.step, saved.time);
  m_layers = core::layerCount(engine->particles(), engine->box());
  m_chain = core::chainModeFrequency(m_scene.contact(), std::max(1.0, m_layers));
  m_sample = sampleIntervalOf(m_scene, m_chain);
  m_observer = std::make_unique<core::BedObserver>(engine->particles(), m_scene.layerWidth);
  m_ids = engine->particles().id;
  std::sort(m_ids.begin(), m_ids.end());
  // What the UI may read without the engine (which the thread re-sorts as it runs): fixed from here on.
  const core::Particles& p = engine->particles();
  m_radius.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) m_radius[rankOf(p.id[i])] = p.radius[i];
  m_box = engine->box();
  m_bank = analysis::BandPassBank(engine->particles().size());
  m_vzMode.assign(engine->particles().size(), 0.0f);
  m_centre = m_chain;
  m_bank.setDesign(analysis::designBandPass(m_centre, kModeBand * m_centre, 1.0 / m_sample));
  const std::lock_guard lock(m_mutex);
  m_engine = std::move(engine);
}

void LiveRun::setStiffness(double kn) {
  m_kn = kn;
  applyStiffness(*m_engine, m_scene, kn, m_lightest);
}

void LiveRun::publish() {
  const core::Particles& p = m_engine->particles();
  const std::lock_guard lock(m_mutex);
  LiveSnapshot& s = m_latest;
  ++s.sequence;
  s.time = m_engine->time();
  s.theta = m_theta;
  s.kn = m_kn;
  s.targetKn = m_targetKn;
  s.dt = m_engine->config().dt;
  s.rate = m_rate;
  s.playing = m_playing;
  // Grains in id order (the engine re-sorts them by cell), so that the UI's per-grain arrays line up.
  const std::size_t n = p.size();
  s.x.resize(3 * n);
  s.v.resize(3 * n);
  s.fixed.resize(n);
  s.vzMode.resize(n);
  const core::Box& box = m_engine->box();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = rankOf(p.id[i]);
    s.x[3 * k] = static_cast<float>(p.x[i] - box.lx * std::floor(p.x[i] / box.lx));
    s.x[3 * k + 1] = static_cast<float>(p.y[i] - box.ly * std::floor(p.y[i] / box.ly));
    s.x[3 * k + 2] = static_cast<float>(p.z[i]);
    s.v[3 * k] = static_cast<float>(p.vx[i]);
    s.v[3 * k + 1] = static_cast<float>(p.vy[i]);
    s.v[3 * k + 2] = static_cast<float>(p.vz[i]);
    s.fixed[k] = p.fixed[i];
    s.vzMode[k] = m_vzMode[k];
  }
  s.modeCentre = m_centre;
  s.rowTime.insert(s.rowTime.end(), m_rowTime.begin(), m_rowTime.end());
  s.rowVz.insert(s.rowVz.end(), m_rowVz.begin(), m_rowVz.end());
  s.rowKe.insert(s.rowKe.end(), m_rowKe.begin(), m_rowKe.end());
  m_rowTime.clear();
  m_rowVz.clear();
  m_rowKe.clear();
  m_status.ready = true;
  m_status.phase = "running";
  m_status.fraction = 1.0;
}

void LiveRun::main() {
  try {
    prepare();
  } catch (const std::exception& e) {
    const std::lock_guard lock(m_mutex);
    m_status.error = e.what();
    m_status.failure = std::current_exception();
    m_status.phase = "failed";
    return;
  }
  try {
    loop();
  } catch (const std::exception& e) {  // e.g. a kn whose step rule cannot be met: the UI reports it and stops
    const std::lock_guard lock(m_mutex);
    m_status.error = e.what();
    m_status.phase = "failed";
  }
}

void LiveRun::loop() {
  publish();
  m_lastPublish = m_paceFrom = Clock::now();
  m_paceTime = m_engine->time();
  std::vector<float> vz(m_vzMode.size());
  for (;;) {
    bool idle = false;
    if (!applyCommands(idle)) return;
    if (idle) continue;
    advance(vz);
    const bool limitReached = m_engine->time() >= m_limit;
    if (limitReached || m_stepBudget == 0 || Clock::now() - m_lastPublish > std::chrono::duration<double>(kPublishSeconds)) {
      publish();
      m_lastPublish = Clock::now();
    }
  }
}

bool LiveRun::applyCommands(bool& idle) {
  std::unique_lock lock(m_mutex);
  for (const LiveCommand& c : m_commands) {
    switch (c.kind) {
      case LiveCommand::Kind::Play: m_playing = true; break;
      case LiveCommand::Kind::Pause: m_playing = false; break;
      case LiveCommand::Kind::Step: m_stepBudget += std::max<std::int64_t>(1, std::llround(c.value)); break;
      case LiveCommand::Kind::Speed: m_speed = std::max(0.0, c.value); break;
      case LiveCommand::Kind::Theta:
        m_theta = c.value;
        m_engine->setGravity(core::chuteGravity(m_theta));
        break;
      case LiveCommand::Kind::Stiffness:
        m_targetKn = c.value;
        m_ramp = planRamp(m_kn, m_targetKn, kSteerEvery * std::abs(std::log(m_targetKn / m_kn)) / std::log(kSteerFactor),
                          m_sample);
        m_rampPart = 0;
        break;
      case LiveCommand::Kind::ModeCentre:
        if (c.value > 0.0 && c.value < 0.45 / m_sample && std::abs(c.value - m_centre) > 0.02 * m_centre) {
          m_centre = c.value;
          m_bank.setDesign(analysis::designBandPass(m_centre, kModeBand * m_centre, 1.0 / m_sample));
        }
        break;
    }
    m_paceFrom = Clock::now();
    m_paceTime = m_engine->time();
  }
  const bool hadCommands = !m_commands.empty();
  m_commands.clear();
  if (m_quit) return false;
  const bool atLimit = m_engine->time() >= m_limit;
  idle = (!m_playing && m_stepBudget == 0) || (m_playing && atLimit);
  if (!idle) return true;
  if (hadCommands) {
    lock.unlock();
    publish();
    return true;
  }
  m_wake.wait_for(lock, std::chrono::milliseconds(20));
  m_paceFrom = Clock::now();
  m_paceTime = m_engine->time();
  return true;
}

// One sampling interval: the ramp's next sub-stage, the steps, the series row, the mode filter, the pace.
void LiveRun::advance(std::vector<float>& vz) {
  if (m_kn != m_targetKn) {
    setStiffness(m_rampPart + 1 >= m_ramp.parts ? m_targetKn : m_ramp.knOf(m_rampPart));
    ++m_rampPart;
  }
  const double dt = m_engine->config().dt;
  const auto steps = std::max<std::int64_t>(1, std::llround(m_sample / dt));
  const auto wallFrom = Clock::now();
  const std::int64_t stride = observerStrideOf(m_scene, *m_engine, m_lightest, steps);
  m_observer->setStride(stride);
  m_engine->run(steps, stride, [&](const core::Engine& e) { m_observer->accumulate(e); });
  const core::BedSample row = m_observer->take();
  m_rowTime.push_back(m_engine->time());
  m_rowVz.push_back(row.vzBed);
  m_rowKe.push_back(row.keTranslational);
  const core::Particles& p = m_engine->particles();
  for (std::size_t i = 0; i < p.size(); ++i) vz[rankOf(p.id[i])] = static_cast<float>(p.vz[i]);
  m_bank.step(vz.data());
  m_vzMode = vz;
  core::fixFallenGrains(*m_engine, m_scene.fixGap);
  if (m_stepBudget > 0) --m_stepBudget;
  const double wall = std::chrono::duration<double>(Clock::now() - wallFrom).count();
  if (wall > 0.0) m_rate = m_rate > 0.0 ? 0.9 * m_rate + 0.1 * (m_sample / wall) : m_sample / wall;
  // Pacing: no faster than the chosen speed (simulated time per wall second).
  if (m_speed > 0.0) {
    const double ahead = (m_engine->time() - m_paceTime) / m_speed -
                         std::chrono::duration<double>(Clock::now() - m_paceFrom).count();
    if (ahead > 0.0) {
      std::unique_lock lock(m_mutex);
      m_wake.wait_for(lock, std::chrono::duration<double>(ahead), [&] { return m_quit || !m_commands.empty(); });
    }
  }
}

}  // namespace booming::run

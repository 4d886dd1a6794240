#include "study/point_pool.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "run/progress.hpp"
#include "run/stop_request.hpp"
#include "io/text_file.hpp"
#include "run/runner.hpp"

extern char** environ;

namespace booming::study {

namespace fs = std::filesystem;

double pointCost(const scene::Scene& s) {
  const double dt = s.timeStepAt(s.kn, 1.0).dt;
  if (!(dt > 0.0)) return 0.0;
  double time = s.runSteps > 0 ? static_cast<double>(s.runSteps) * dt : s.runTime;
  // The stages before the run that this scene runs (from a state saved mid-protocol, counted as from the pour).
  const std::optional<scene::Stage> from = s.startFrom() == scene::StartFrom::Pour ? scene::Stage::Pour : s.startStage();
  switch (from.value_or(scene::Stage::Pour)) {
    case scene::Stage::Pour: time += s.pourTime + s.tiltTime + s.rampTime; break;
    case scene::Stage::Tilt: time += s.tiltTime + s.rampTime; break;
    case scene::Stage::Ramp: time += s.rampTime; break;
    case scene::Stage::Run:
    case scene::Stage::Done: break;
  }
  return static_cast<double>(s.count) * time / dt;
}

PointPool::PointPool(int workers, bool force, std::string label, int threads)
    : m_workers(std::max(1, workers)), m_threads(std::max(1, threads)), m_force(force), m_label(std::move(label)) {
  // One stop mechanism for the whole program (run/stop_request): the first signal is recorded and forwarded to
  // the running points, which checkpoint and stop; a second one ends this process at once.
  run::catchStopSignals();
}

PointPool::~PointPool() {
  // An exception left points running: stop them (their checkpoints stay for a rerun).
  for (const Running& r : m_running) {
    kill(r.pid, SIGTERM);
    int status = 0;
    waitpid(r.pid, &status, 0);
  }
}

bool PointPool::start(const std::string& name, scene::Scene s, const fs::path& dir, double cost) {
  if (!m_force && fs::exists(dir / "summary.json")) {
    m_expected -= cost;
    return false;
  }
  s.threads = m_threads;
  const fs::path sceneFile = fs::path(dir.string() + ".toml");
  const fs::path log = fs::path(dir.string() + ".log");
  io::writeTextAtomically(sceneFile, scene::toToml(s));
  // This very program (/proc/self/exe stays this image even if the file is rebuilt meanwhile).
  const std::string threads = std::to_string(m_threads);
  std::vector<std::string> args = {"booming", "--threads", threads, "run"};
  const bool resume = !m_force && fs::exists(dir / "state.h5");
  if (resume) {
    args.insert(args.end(), {"--resume", dir.string()});  // a checkpoint: continue it
  } else {
    // A fresh run (the folder, if any, holds only an unfinished start or is rerun by --force).
    args.insert(args.end(), {sceneFile.string(), "-o", dir.string(), "--force"});
    fs::remove(dir / "analysis.json");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // A resumed point's log continues; a fresh one starts over (its progress is read from the log).
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | (resume ? O_APPEND : O_TRUNC),
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Each point in a process group of its own: a terminal's Ctrl-C reaches this process only, which forwards it
  // once (a point that got it twice would stop without its checkpoint).
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int error = posix_spawn(&pid, "/proc/self/exe", &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (error != 0) throw std::runtime_error(fmt::format("cannot start booming for {}: {}", name, std::strerror(error)));
  m_running.push_back({pid, name, dir, log, cost, resume ? runningFraction(log) : 0.0});
  fmt::print("{}: started (process {}, {}; its log: {})\n", name, pid, m_threads == 1 ? std::string("one thread") : fmt::format("{} threads", m_threads),
             log.string());
  std::fflush(stdout);
  return true;
}

// The running point's progress from its log: the last "NN.N%" of its run stage (its progress bar prints a line
// every 10% when not on a terminal), 0 before the run stage.
double PointPool::runningFraction(const fs::path& log) {
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const std::size_t at = s.rfind("\nrun ");
  if (at == std::string::npos) return 0.0;
  const std::string tail = s.substr(at);
  static const std::regex percent("([0-9.]+)%");
  double fraction = 0.0;
  for (auto it = std::sregex_iterator(tail.begin(), tail.end(), percent); it != std::sregex_iterator(); ++it) {
    fraction = std::stod((*it)[1]) / 100.0;
  }
  return std::clamp(fraction, 0.0, 1.0);
}

void PointPool::showProgress() const {
  double running = 0.0, worked = m_worked;
  std::string names;
  for (const Running& r : m_running) {
    const double f = runningFraction(r.log);
    running += f * r.cost;
    worked += std::max(f - r.baseline, 0.0) * r.cost;
    names += fmt::format("{}{} {:.0f}%", names.empty() ? "" : ", ", r.name, 100.0 * f);
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_started).count();
  const double done = m_done + running;
  const double whole = m_before + m_expected;
  const double fraction = whole > 0.0 ? std::clamp((m_before + done) / whole, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(std::lround(28.0 * fraction));
  // The rate from what this process ran (not the part of a resumed segment run before it).
  const double rate = elapsed > 0.0 ? worked / elapsed : 0.0;
  const std::string eta = done > m_expected ? "beyond the estimate"
                          : rate > 0.0 && elapsed > 5.0 ? fmt::format("{}{}", run::formatDuration((m_expected - done) / rate),
                                                                      m_bound ? " or less (the points known)" : "")
                                                        : "?";
  fmt::print(stderr, "{} [{}{}] {:5.1f}%  {:.3g} grain-steps/s  ETA {}  running: {}\n", m_label, std::string(filled, '#'),
             std::string(28 - filled, '.'), 100.0 * fraction, rate, eta, names);
}

PointPool::Finished PointPool::waitOne() {
  if (m_running.empty()) throw std::logic_error("PointPool::waitOne with nothing running");
  int status = 0;
  pid_t pid = 0;
  // Poll so that the progress shows every 10 s.
  for (int tick = 0; pid <= 0; ++tick) {
    for (const Running& r : m_running) {
      const pid_t got = waitpid(r.pid, &status, WNOHANG);
      if (got < 0 && errno != EINTR) throw std::runtime_error(fmt::format("waitpid for {}: {}", r.name, std::strerror(errno)));
      if (got == r.pid) {
        pid = got;
        break;
      }
    }
    if (pid > 0) break;
    if (run::stopSignal() != 0 && !m_forwarded) {
      m_forwarded = true;
      for (const Running& r : m_running) kill(r.pid, run::stopSignal());
      fmt::print(stderr, "study: {} received: the {} running point(s) checkpoint and stop (a second signal ends this process "
                         "at once)\n", run::signalName(run::stopSignal()), m_running.size());
    }
    if (tick % 100 == 99) showProgress();
    usleep(100000);
  }
  const auto it = std::find_if(m_running.begin(), m_running.end(), [&](const Running& r) { return r.pid == pid; });
  const Running r = *it;
  m_running.erase(it);
  if (m_forwarded) {
    // Stopping: the others are waited for too, then the caller is told.
    if (!m_running.empty()) return waitOne();
    throw Stopped(run::stopSignal(), fmt::format("stopped by {}: the running points stopped, each resumes from its last checkpoint",
                                                 run::signalName(run::stopSignal())));
  }
  m_done += r.cost;
  m_worked += (1.0 - r.baseline) * r.cost;
  showProgress();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(r.log);
    std::string line, last;
    while (std::getline(in, line)) {
      if (!line.empty()) last = line;
    }
    return {r.name, fmt::format("{} failed ({}): {} (whole log: {})", r.name,
                                WIFEXITED(status) ? fmt::format("exit {}", WEXITSTATUS(status)) : fmt::format("signal {}", WTERMSIG(status)),
                                last, r.log.string())};
  }
  return {r.name, ""};
}

}  // namespace booming::study

#pragma once
// A progress bar on stderr: stage, fraction, simulated time, rate in the stage's own unit (engine steps and
// grain-steps, or video frames) and ETA. On a terminal it redraws one line at most 4 times a second;
// otherwise (logs, CI) it prints a line every 10%, and one when the first ETA is known.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "run/runner.hpp"

namespace booming::run {

// "42 s", "7.5 min", "3.2 h", "2.1 days".
std::string formatDuration(double seconds);

// The rate of a stage's work and the time it has left, from reports of the units done so far. The first
// report ends the warm-up (the first chunk of a stage also builds neighbour lists, fills caches and opens
// files: counted in, it made the first ETA several times too long), and the rate is measured from it, once
// over at least kMinSeconds: until then there is no rate and no ETA rather than a wrong one.
class RateMeter {
 public:
  static constexpr double kMinSeconds = 1.0;
  // `done` units complete `seconds` after the stage began.
  void add(double seconds, std::int64_t done);
  std::optional<double> rate() const;  // units per second since the warm-up
  std::optional<double> secondsLeft(std::int64_t total) const;

 private:
  std::optional<double> m_firstSeconds;
  std::int64_t m_firstDone = 0;
  double m_seconds = 0.0;
  std::int64_t m_done = 0;
};

// What a bar counts: engine steps (shown as steps/s and grain-steps/s) or video frames (frames/s).
enum class ProgressUnit { Steps, Frames };

class ProgressBar {
 public:
  using Clock = std::function<double()>;                              // seconds, monotonic
  using Writer = std::function<void(const std::string& line, bool final)>;  // one line, without a newline
  // grains: the grains each step moves (Steps only).
  ProgressBar(std::string stage, std::int64_t total, ProgressUnit unit, std::int64_t grains = 0);
  // With a clock and a writer of log lines (a line every 10%, and when the first ETA is known): for tests.
  ProgressBar(std::string stage, std::int64_t total, ProgressUnit unit, std::int64_t grains, Clock clock, Writer writer);
  // Reports that `done` of the total units are complete at simulated time `time` (sqrt(d/g)).
  void update(std::int64_t done, double time);
  // Prints the final line with the stage's measured throughput (all of its wall time).
  void finish(double time);
  double elapsedSeconds() const;

 private:
  void draw(std::int64_t done, double time, bool final);
  std::string rateText(double perSecond) const;

  std::string m_stage;
  std::int64_t m_total;
  ProgressUnit m_unit;
  std::int64_t m_grains;
  Clock m_clock;
  Writer m_writer;
  bool m_terminal;
  double m_start;
  double m_lastDraw;
  int m_lastDecile = -1;
  bool m_etaShown = false;
  RateMeter m_meter;
};

// A progress bar per stage of a run; every stage counts engine steps.
class StageProgress : public run::ProgressSink {
 public:
  void beginStage(const std::string& stage, std::int64_t totalSteps, std::int64_t grains) override {
    m_bar = std::make_unique<ProgressBar>(stage, totalSteps, ProgressUnit::Steps, grains);
  }
  void update(std::int64_t stageSteps, double time) override { m_bar->update(stageSteps, time); }
  void endStage(double time) override { m_bar->finish(time); }

 private:
  std::unique_ptr<ProgressBar> m_bar;
};

}  // namespace booming::run

#pragma once
// A progress bar on stderr: stage, fraction, simulated time, rate and ETA. On a terminal it redraws one
// line at most 4 times a second; otherwise (logs, CI) it prints a line every 10%.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "run/runner.hpp"

namespace booming::run {

// "42 s", "7.5 min", "3.2 h", "2.1 days".
std::string formatDuration(double seconds);

class ProgressBar {
 public:
  // grains = 0: the steps are frames (a frame rate, no grain-steps).
  ProgressBar(std::string stage, std::int64_t totalSteps, std::int64_t grains);
  // Reports that `done` of the total steps are complete at simulated time `time` (sqrt(d/g)).
  void update(std::int64_t done, double time);
  // Prints the final line with the measured throughput.
  void finish(double time);
  double elapsedSeconds() const;

 private:
  void draw(std::int64_t done, double time, bool final);

  std::string m_stage;
  std::int64_t m_total;
  std::int64_t m_grains;
  bool m_terminal;
  int m_lastDecile = -1;
  std::chrono::steady_clock::time_point m_start;
  std::chrono::steady_clock::time_point m_lastDraw;
};

// A progress bar per stage of a run.
class StageProgress : public run::ProgressSink {
 public:
  void beginStage(const std::string& stage, std::int64_t totalSteps, std::int64_t grains) override {
    m_bar = std::make_unique<ProgressBar>(stage, totalSteps, grains);
  }
  void update(std::int64_t stageSteps, double time) override { m_bar->update(stageSteps, time); }
  void endStage(double time) override { m_bar->finish(time); }

 private:
  std::unique_ptr<ProgressBar> m_bar;
};

}  // namespace booming::run

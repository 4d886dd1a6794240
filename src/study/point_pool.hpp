#pragma once
// Runs a study's points a few at a time, each `booming run` in a process of its own (HDF5, OpenMP and the
// engine's state stay per process), one engine thread each: on 2 cores two one-thread runs make 1.2x the
// grain-steps per second of one two-thread run. The caller decides what runs next (a bisection's next step
// depends on the last one), the pool starts it, shows the progress of everything running with a rate and an
// ETA, and hands each finished point back for analysis in this process. A point already run is not started
// again; one with a checkpoint and no summary resumes from it. Destroyed while points run (an exception), it
// stops them: their last checkpoints stay for a rerun.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "study/segment_runner.hpp"

namespace booming::study {

class PointPool : public SegmentRunner {
 public:
  // `workers` processes at once, `threads` engine threads each; `force` reruns points already done; `label` starts
  // its progress lines.
  PointPool(int workers, bool force, std::string label = "study", int threads = 1);
  ~PointPool() override;
  PointPool(const PointPool&) = delete;
  PointPool& operator=(const PointPool&) = delete;

  int workers() const { return m_workers; }
  bool idleWorker() const override { return static_cast<int>(m_running.size()) < m_workers; }
  bool busy() const override { return !m_running.empty(); }
  // Starts `scene` into `dir` (its scene file and log beside it: DIR.toml, DIR.log). `cost` weighs it for the
  // ETA (grain-steps). Returns false without starting when the point was run before (summary.json there).
  bool start(const std::string& name, scene::Scene scene, const std::filesystem::path& dir, double cost) override;
  // On SIGTERM, SIGINT or SIGHUP (while the pool exists) the running points get the same signal, checkpoint
  // and stop (a second signal ends the whole process group at once); waitOne then throws Stopped once they have.
  Finished waitOne() override;
  // The total cost of the points that the caller will start, for the ETA.
  void expect(double cost) override { m_expected += cost; }
  void expectAtMost(double cost) override {
    m_expected = m_done + cost;
    m_bound = true;
  }
  void alreadyDone(double cost) override { m_before += cost; }

 private:
  struct Running {
    pid_t pid;
    std::string name;
    std::filesystem::path dir, log;
    double cost;
    double baseline = 0.0;  // the fraction a resumed segment had run before this process (its log's last progress)
  };
  void showProgress() const;
  static double runningFraction(const std::filesystem::path& log);

  int m_workers;
  int m_threads;
  bool m_force;
  std::string m_label;
  bool m_forwarded = false;
  bool m_bound = false;  // m_expected is an upper bound (expectAtMost), not an estimate
  std::vector<Running> m_running;
  double m_expected = 0.0, m_done = 0.0;
  double m_worked = 0.0;  // of m_done, what this process ran (a resumed segment's earlier part left out): the rate's
  double m_before = 0.0;  // done by earlier processes: in the fraction, not in the rate or the ETA's rate
  std::chrono::steady_clock::time_point m_started = std::chrono::steady_clock::now();
};

// The grain-steps a point's scene asks for (its stages' times at its kn's time step; a pour counted whole).
double pointCost(const scene::Scene& scene);

}  // namespace booming::study

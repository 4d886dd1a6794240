#pragma once
// booming reproduce [--quick]: the paper's study, run and laid beside the paper's statements in
// recordings/reproduce/report.md with its plots. Both plans start from prepared steady flows at kn d/mg = 2e4
// and theta = 20 (assets/reproduce/, made by scripts/prepare-reproduce). --quick covers kn d/mg in
// {2e4, 6.3e4, 2e5}, N in {8000, 12000, 16000} at kn = 2e4, sigma in {0.05, 0.2}, theta = 0, 5 bisection
// steps for the angle of repose and the beds beyond the paper, with records of 40 sqrt(d/g); the full plan
// takes kn to 2e6 and N to 32000 with 200 sqrt(d/g) records (about 9 hours on 2 cores after 2 hours preparing its N = 24000 and 32000 states: docs/analysis.md).
// Points run two at a time in processes of their own (--jobs); every point is resumable: a rerun skips what
// is done.

#include <filesystem>

namespace booming::app {

struct ReproduceOptions {
  bool quick = false;
  bool smoke = false;        // the study's machinery end to end on beds of 500 grains in about a minute (a check, not the paper)
  std::filesystem::path output = "recordings/reproduce";
  bool force = false;        // rerun the points already done
  int threads = 0;           // engine threads (0: the scenes' 2) when the points run one at a time (jobs = 1)
  int jobs = 2;              // points at once, each a process with one engine thread (1: one at a time, in this process)
  double diameter = 200e-6;  // m, for the report's Hz
  bool dryRun = false;       // the study: print what runs next, run nothing
  bool reportOnly = false;   // the study: write its report and figures from what is done so far, run nothing
};

int reproduceCommand(const ReproduceOptions& options);

}  // namespace booming::app

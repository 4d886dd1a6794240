#pragma once
// booming reproduce [--quick]: the paper's study, run and laid beside the paper's statements in
// recordings/reproduce/report.md with its plots. --quick (about 12 minutes on 2 cores) starts from the
// shipped steady states of assets/reproduce/ (scripts/prepare-reproduce makes them) and covers kn d/mg in
// {2e4, 6.3e4, 2e5}, N in {8000, 12000, 16000} at kn = 2e4, sigma in {0.05, 0.2}, theta = 0, and 5 bisection
// steps for the angle of repose, with records of 40 sqrt(d/g). Without --quick every point is prepared by
// the protocol and the records are the paper's (many hours on 2 cores); every point is resumable: a rerun
// skips what is done.

#include <filesystem>

namespace booming::app {

struct ReproduceOptions {
  bool quick = false;
  bool smoke = false;        // the study's machinery end to end on beds of 500 grains in about a minute (a check, not the paper)
  std::filesystem::path output = "recordings/reproduce";
  bool force = false;        // rerun the points already done
  int threads = 0;           // engine threads (0: the scenes' 2)
  double diameter = 200e-6;  // m, for the report's Hz
};

int reproduceCommand(const ReproduceOptions& options);

}  // namespace booming::app

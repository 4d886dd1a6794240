#pragma once
// booming sweep: every point of a scene's [sweep] (sweep.key over sweep.values, each once per sweep.seeds)
// run through the protocol and analysed, then one results table (sweep.csv, sweep.h5) with the power laws
// fitted to it (fits.json: frequency and amplitude against the swept key, frequency against nL, with their
// errors; seed ensembles give each point's error bar) and a plot (sweep.png). A rerun skips the points
// already done and resumes the interrupted ones. The runs go through the study's segment runner: two local
// processes at a time (--jobs), one engine thread each, or under `mpirun -n K` the K - 1 ranks other than 0.

#include <filesystem>
#include <string>
#include <vector>

#include "analysis/bed_modes.hpp"

namespace booming::app {

struct SweepOptions {
  std::string scene;
  std::vector<std::string> overrides;
  std::filesystem::path output;       // default recordings/<scene.name>/
  bool force = false;                 // rerun every point
  analysis::AnalysisWindow window;
  int jobs = 2;                       // runs at once, each a process with one engine thread (MPI: the ranks)
};

int sweepCommand(const SweepOptions& options);

}  // namespace booming::app

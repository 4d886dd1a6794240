#pragma once
// Where a study's segments run: local processes (PointPool, the default: one `booming run` per segment, one
// engine thread each) or, when the program was launched by mpirun, the MPI ranks (MpiPool: rank 0 schedules,
// every other rank runs the segments it is sent in-process, one engine thread each), so that a cluster runs the
// same study unchanged. Both take the same calls; the caller decides what runs next.

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "scene/scene.hpp"

namespace booming::study {

class SegmentRunner {
 public:
  virtual ~SegmentRunner() = default;
  virtual bool idleWorker() const = 0;
  virtual bool busy() const = 0;
  // Starts `scene` into `dir` (its scene file beside it: DIR.toml). `cost` weighs it for the ETA (grain-steps).
  // Returns false without starting when it was run before (summary.json there) and `force` is off.
  virtual bool start(const std::string& name, scene::Scene scene, const std::filesystem::path& dir, double cost) = 0;
  struct Finished {
    std::string name, failure;  // failure: "" when it ran, else why (naming its log)
  };
  // Waits for a running segment to end.
  virtual Finished waitOne() = 0;
  // The total cost of what the caller will start, for the ETA.
  virtual void expect(double cost) = 0;
  // Replaces that total as the caller learns: what has finished in this process plus `cost`, an upper bound on what
  // the points known so far still run (the ETA then says so; points derived later add to it).
  virtual void expectAtMost(double cost) = 0;
  // Work done before this process started (a resumed study): counted in the fraction done, not in the rate.
  virtual void alreadyDone(double cost) = 0;
  // Thrown by waitOne once a stop signal has ended every running segment.
  struct Stopped : std::runtime_error {
    int signal;
    Stopped(int s, const std::string& what) : std::runtime_error(what), signal(s) {}
  };
};

// MPI ranks when launched by mpirun with at least 2 ranks, else `jobs` local processes.
std::unique_ptr<SegmentRunner> makeSegmentRunner(int jobs, bool force, const std::string& label = "study", int threads = 1);

// Under mpirun, on a rank other than 0: serves the segments rank 0 sends until it says stop, and returns true
// (the command then ends). Elsewhere returns false at once.
bool serveSegmentsIfWorker();

// The rank of this process under mpirun (0 otherwise), and the number of ranks (1 otherwise).
int mpiRank();
int mpiSize();

}  // namespace booming::study

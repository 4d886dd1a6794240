#include "study/segment_runner.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <map>
#include <vector>

#include "run/progress.hpp"
#include "run/runner.hpp"
#include "study/point_pool.hpp"

#ifdef BOOMING_WITH_MPI
#include <mpi.h>
#endif

namespace booming::study {

namespace fs = std::filesystem;

namespace {

#ifdef BOOMING_WITH_MPI
// MPI, initialised once when launched by mpirun (Open MPI or a PMI launcher) and finalised at exit.
struct Mpi {
  bool on = false;
  int rank = 0, size = 1;
  Mpi() {
    if (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE")) {
      MPI_Init(nullptr, nullptr);
      on = true;
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
  }
  ~Mpi() {
    if (on) MPI_Finalize();
  }
};
Mpi& mpi() {
  static Mpi m;
  return m;
}

constexpr int kJob = 1, kDone = 2;

void sendText(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}
std::string receiveText(int from, int tag, int* source) {
  MPI_Status status;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &status);
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (source) *source = status.MPI_SOURCE;
  return text;
}

// Rank 0: sends each segment (name, folder, scene TOML) to a free rank and waits for their answers.
class MpiPool : public SegmentRunner {
 public:
  explicit MpiPool(bool force) : m_force(force) {
    for (int r = 1; r < mpi().size; ++r) m_free.push_back(r);
  }
  ~MpiPool() override {
    // Whatever still runs is waited for, then every worker is told to stop (an empty job).
    while (!m_running.empty()) {
      int source = 0;
      receiveText(MPI_ANY_SOURCE, kDone, &source);
      m_running.erase(source);
    }
    for (int r = 1; r < mpi().size; ++r) sendText("", r, kJob);
  }
  bool idleWorker() const override { return !m_free.empty(); }
  bool busy() const override { return !m_running.empty(); }
  bool start(const std::string& name, scene::Scene s, const fs::path& dir, double cost) override {
    if (!m_force && fs::exists(dir / "summary.json")) return false;
    s.threads = 1;
    const int rank = m_free.back();
    m_free.pop_back();
    m_running[rank] = name;
    m_cost[name] = cost;
    sendText(name + '\n' + dir.string() + '\n' + (m_force ? "force" : "keep") + '\n' + scene::toToml(s), rank, kJob);
    fmt::print("{}: started on rank {}\n", name, rank);
    std::fflush(stdout);
    return true;
  }
  Finished waitOne() override {
    int source = 0;
    const std::string failure = receiveText(MPI_ANY_SOURCE, kDone, &source);
    const std::string name = m_running.at(source);
    m_running.erase(source);
    m_free.push_back(source);
    m_done += m_cost[name];
    fmt::print(stderr, "study: {} done on rank {} ({:.0f}% of the expected work)\n", name, source,
               m_expected + m_before > 0.0 ? 100.0 * (m_before + m_done) / (m_expected + m_before) : 0.0);
    return {name, failure};
  }
  void expect(double cost) override { m_expected += cost; }
  void expectAtMost(double cost) override { m_expected = m_done + cost; }
  void alreadyDone(double cost) override { m_before += cost; }

 private:
  bool m_force;
  std::vector<int> m_free;
  std::map<int, std::string> m_running;
  std::map<std::string, double> m_cost;
  double m_expected = 0.0, m_done = 0.0, m_before = 0.0;
};
#endif

}  // namespace

int mpiRank() {
#ifdef BOOMING_WITH_MPI
  return mpi().rank;
#else
  return 0;
#endif
}

int mpiSize() {
#ifdef BOOMING_WITH_MPI
  return mpi().size;
#else
  return 1;
#endif
}

std::unique_ptr<SegmentRunner> makeSegmentRunner(int jobs, bool force, const std::string& label, int threads) {
#ifdef BOOMING_WITH_MPI
  if (mpi().size > 1) {
    fmt::print("study: {} MPI ranks: rank 0 schedules, {} run segments\n", mpi().size, mpi().size - 1);
    return std::make_unique<MpiPool>(force);
  }
#endif
  return std::make_unique<PointPool>(jobs, force, label, threads);
}

bool serveSegmentsIfWorker() {
#ifdef BOOMING_WITH_MPI
  if (mpi().size <= 1 || mpi().rank == 0) return false;
  while (true) {
    const std::string job = receiveText(0, kJob, nullptr);
    if (job.empty()) return true;
    const std::size_t a = job.find('\n'), b = job.find('\n', a + 1), c = job.find('\n', b + 1);
    const std::string name = job.substr(0, a);
    const fs::path dir = job.substr(a + 1, b - a - 1);
    const bool force = job.substr(b + 1, c - b - 1) == "force";
    std::string failure;
    try {
      fmt::print("{}: on rank {}\n", name, mpi().rank);
      std::fflush(stdout);
      run::StageProgress progress;
      if (!force && fs::exists(dir / "state.h5") && !fs::exists(dir / "summary.json")) {
        run::Runner::resume(dir, &progress, 1)->run();
      } else {
        const scene::Scene s = scene::parseScene(job.substr(c + 1), name + " (sent by rank 0)");
        run::Runner runner(s, dir, &progress);
        fs::create_directories(dir);
        for (const auto& f : run::outputFiles()) fs::remove(dir / f);
        runner.run();
      }
    } catch (const std::exception& e) {
      failure = fmt::format("{} failed on rank {}: {}", name, mpi().rank, e.what());
    }
    sendText(failure, 0, kDone);
  }
#else
  return false;
#endif
}

}  // namespace booming::study

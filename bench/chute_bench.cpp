// Engine-only benchmark on the LAMMPS granular chute state: throughput (atom-steps/s) and resident memory.
//   chute_bench DATA STEPS THREADS [REPLICAS]   (REPLICAS = 2 tiles the state 2 x 2 in x and y)
// Prints one line of key=value pairs.

#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/engine.hpp"
#include "core/presets.hpp"
#include "io/lammps_data.hpp"

using namespace booming;

namespace {

// VmRSS and VmHWM of this process, bytes.
std::pair<long, long> residentMemory() {
  std::ifstream status("/proc/self/status");
  std::string key;
  long rss = 0, hwm = 0;
  while (status >> key) {
    if (key == "VmRSS:") status >> rss;
    if (key == "VmHWM:") status >> hwm;
  }
  return {rss * 1024, hwm * 1024};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: chute_bench DATA STEPS THREADS [REPLICAS]\n");
    return 2;
  }
  const long steps = std::atol(argv[2]);
  const int threads = std::atoi(argv[3]);
  const int replicas = argc > 4 ? std::atoi(argv[4]) : 1;
  io::LammpsData data = io::readLammpsData(argv[1], {2});
  core::Particles tiled;
  core::Box box = data.box;
  if (replicas > 1) {
    const core::Particles& p = data.particles;
    std::int64_t id = 1;
    tiled.reserve(p.size() * replicas * replicas);
    for (int a = 0; a < replicas; ++a) {
      for (int b = 0; b < replicas; ++b) {
        for (std::size_t i = 0; i < p.size(); ++i) {
          tiled.add(id++, p.x[i] + a * data.box.lx, p.y[i] + b * data.box.ly, p.z[i], p.radius[i], p.mass[i],
                    p.fixed[i] != 0, p.type[i]);
          tiled.vx.back() = p.vx[i];
          tiled.vy.back() = p.vy[i];
          tiled.vz.back() = p.vz[i];
          tiled.wx.back() = p.wx[i];
          tiled.wy.back() = p.wy[i];
          tiled.wz.back() = p.wz[i];
        }
      }
    }
    box.lx *= replicas;
    box.ly *= replicas;
  } else {
    tiled = std::move(data.particles);
  }
  data = {};
  core::EngineConfig config = core::lammpsChuteBenchmark(core::NormalLaw::Hooke, threads);
  if (std::getenv("BOOMING_SKIN")) config.skin = std::atof(std::getenv("BOOMING_SKIN"));
  const std::size_t n = tiled.size();
  core::Engine engine(std::move(tiled), box, config);
  engine.setup();
  const auto start = std::chrono::steady_clock::now();
  engine.run(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto [rss, hwm] = residentMemory();
  const struct mallinfo2 heap = mallinfo2();
  const long live = static_cast<long>(heap.uordblks + heap.hblkhd);  // bytes in use (brk heap + mmapped)
  std::printf("grains=%zu steps=%ld threads=%d wall=%.4f atom_steps_per_s=%.5e rss_bytes=%ld hwm_bytes=%ld "
              "heap_bytes=%ld backend_bytes=%zu pairs=%zu contacts=%zu rebuilds=%llu ke=%.10f\n",
              n, steps, threads, wall, static_cast<double>(n) * steps / wall, rss, hwm, live, engine.stats().bytes, engine.stats().pairs, engine.stats().contacts,
              static_cast<unsigned long long>(engine.stats().rebuilds), engine.translationalKineticEnergy());
  return 0;
}

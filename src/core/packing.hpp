#pragma once
// Initial arrangements of grains: polydisperse diameters, a simple chute bed on a rough fixed base, and
// dense random packings for tests. Units: d, m.

#include <cstdint>
#include <random>
#include <vector>

#include "core/engine.hpp"

namespace booming::core {

// n diameters uniform in [d (1 - sigma), d (1 + sigma)] with d = 1. Throws ParameterError unless
// 0 <= sigma < 1.
std::vector<double> polydisperseDiameters(std::size_t n, double sigma, std::mt19937_64& rng);

struct ChuteBedSpec {
  double lx = 20.0;          // d
  double ly = 10.0;          // d
  std::size_t mobile = 2000; // mobile grains
  double sigma = 0.0;        // polydispersity half-width
  std::uint64_t seed = 1;
};

// A quick chute start (not the paper's pour protocol): one layer of fixed grains on a jittered square grid
// near z = 0.5 as a rough base, and the mobile grains on a loose cubic lattice above it with small random
// velocities. Grain masses are d^3 (density 6/pi). Ids: base grains first.
Particles makeChuteBed(const ChuteBedSpec& spec, Box& box);

// `n` mobile grains of diameter 1 on a jittered simple cubic lattice filling a fully periodic cube whose
// spacing is `spacing` (< 1 makes every lattice neighbour overlap by 1 - spacing), with random velocities of
// r.m.s. `speed` per component (zero total momentum). box.lz is set (fully periodic).
Particles makeDensePeriodicPacking(int perSide, double spacing, double jitter, double speed, std::uint64_t seed,
                                   Box& box);

}  // namespace booming::core

#pragma once
// Named parameter sets shared by the command line, the benchmarks and the tests.

#include "core/engine.hpp"

namespace booming::core {

// LAMMPS's granular chute benchmark (tests/data/lammps-chute/README.md): gran/hooke/history with
// kn = 2e5, kt = 2 kn / 7, gamma_n = 50, gamma_t = 0, mu = 0.5; dt = 1e-4; skin 0.1; gravity 1 tilted 26
// degrees. (Grains of data.chute have mass pi/6.)
inline EngineConfig lammpsChuteBenchmark(NormalLaw law = NormalLaw::Hooke, int threads = 1) {
  EngineConfig config;
  config.contact = {law, 2e5, 2.0 / 7.0 * 2e5, 50.0, 0.0, 0.5};
  config.dt = 1e-4;
  config.skin = 0.1;
  config.gravity = chuteGravity(26.0);
  config.threads = threads;
  return config;
}

}  // namespace booming::core

// Elastic (e_n = 1), frictionless (mu = 0) grains in a fully periodic box without gravity conserve the
// total energy (kinetic plus contact springs) up to the O(dt^2) error of velocity Verlet, and momentum
// to round-off.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "core/packing.hpp"

using namespace booming::core;

namespace {

struct EnergyRun {
  double maxRelativeError = 0.0;
  double rmsRelativeError = 0.0;
  double momentumDrift = 0.0;
  std::uint64_t rebuilds = 0;
};

EnergyRun runElastic(double stepsPerCollision, double duration, std::uint64_t seed) {
  Box box;
  // Dense (packing fraction 0.53), lightly stressed (overlaps ~0.005 d): every grain touching its lattice neighbours,
  // colliding all the time. (A prestressed lattice, spacing 0.985, stores 20 times its kinetic energy in
  // the springs; its error then sits at the velocity-Verlet bound (w dt)^2 / 4 ~ 1e-3 itself.)
  Particles p = makeDensePeriodicPacking(6, 0.995, 0.02, 0.5, seed, box);
  EngineConfig config;
  config.contact = paperContact(2e4, 1.0, 0.0);
  config.gravity.setZero();
  config.dt = chooseTimeStep(config.contact, 1.0, std::nullopt, stepsPerCollision).dt;
  config.threads = 2;
  Engine engine(std::move(p), box, config);
  engine.setup();
  const auto total = [&] {
    return engine.translationalKineticEnergy() + engine.rotationalKineticEnergy() + engine.elasticEnergy();
  };
  const double e0 = total();
  const Eigen::Vector3d p0 = engine.totalMomentum();
  const auto steps = static_cast<std::int64_t>(duration / config.dt);
  const std::int64_t every = std::max<std::int64_t>(1, steps / 2000);
  EnergyRun out;
  double sumSquares = 0.0;
  int samples = 0;
  for (std::int64_t s = 0; s < steps; s += every) {
    engine.run(every);
    const double err = (total() - e0) / e0;
    out.maxRelativeError = std::max(out.maxRelativeError, std::fabs(err));
    sumSquares += err * err;
    ++samples;
    out.momentumDrift = std::max(out.momentumDrift, (engine.totalMomentum() - p0).norm());
  }
  out.rmsRelativeError = std::sqrt(sumSquares / samples);
  out.rebuilds = engine.stats().rebuilds;
  return out;
}

}  // namespace

TEST(EnergyConservation, ElasticFrictionlessPackingKeepsEnergyWithin1e3Over1e5Steps) {
  const double tc = collisionTime(2e4, 0.0, 0.5);
  const EnergyRun r = runElastic(50.0, 1e5 * tc / 50.0, 1);
  RecordProperty("max_relative_energy_error", std::to_string(r.maxRelativeError));
  std::printf("max relative energy error %.3e, momentum drift %.3e, rebuilds %llu\n", r.maxRelativeError,
              r.momentumDrift, static_cast<unsigned long long>(r.rebuilds));
  EXPECT_LT(r.maxRelativeError, 1e-3);
  EXPECT_GT(r.rebuilds, 5u);  // grains moved: the list was rebuilt along the way
  // Momentum: each pair force is equal and opposite, so only round-off remains (36 grains x v ~ 0.3).
  EXPECT_LT(r.momentumDrift, 1e-11);
}

TEST(EnergyConservation, EnergyErrorScalesAsDtSquared) {
  const std::vector<double> resolutions{25.0, 50.0, 100.0};
  const double tc = collisionTime(2e4, 0.0, 0.5);
  const double duration = 400 * tc;
  // Least-squares slope of log(rms error) against log(dt) over 3 step sizes x 3 seeds.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    for (double res : resolutions) {
      const EnergyRun r = runElastic(res, duration, seed);
      const double x = std::log(tc / res);
      const double y = std::log(r.rmsRelativeError);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      ++n;
    }
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  std::printf("fitted exponent of the rms energy error in dt: %.3f\n", slope);
  EXPECT_NEAR(slope, 2.0, 0.5) << "fitted exponent " << slope;
}

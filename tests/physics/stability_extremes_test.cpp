// Stability at the extremes of the parameter space: short runs, sized in steps, at every extreme the issue
// names, each with no NaN and its energy balance closed within the watchdog's default tolerance (1% of the
// energy that flowed and is held). They start from LAMMPS's flowing chute (32000 grains moving at several
// sqrt(gd), 16,000 contacts), so every run collides, slides and dissipates from its first step; N = 100 from a
// bed falling onto a rough base, N = 128,000 from the chute tiled 2 x 2, sigma = 0.3 from the chute spread by
// 1.3 with diameters in [0.7, 1.3].

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "core/contact_model.hpp"
#include "core/engine.hpp"
#include "core/packing.hpp"
#include "core/protocol.hpp"
#include "io/lammps_data.hpp"

using namespace booming;
using namespace booming::core;

namespace {

struct Extreme {
  std::string name;
  double kn = 2e5, restitution = 0.88, mu = 0.5, theta = 26.0, stepsPerCollision = 50.0;
  std::string start = "chute";  // chute | small | tiled | spread
  std::int64_t steps = 1000;
};

Particles startFor(const Extreme& x, Box& box) {
  const io::LammpsData chute =
      io::readLammpsData(std::filesystem::path(BOOMING_TEST_DATA) / "lammps-chute" / "data.chute.gz", {2});
  box = chute.box;
  if (x.start == "small") {
    ChuteBedSpec spec;
    spec.mobile = 100;
    return makeChuteBed(spec, box);
  }
  Particles p = chute.particles;
  if (x.start == "tiled") {
    Particles tiled;
    std::int64_t id = 1;
    for (int ix = 0; ix < 2; ++ix) {
      for (int iy = 0; iy < 2; ++iy) {
        for (std::size_t i = 0; i < p.size(); ++i) {
          tiled.add(id++, p.x[i] + ix * box.lx, p.y[i] + iy * box.ly, p.z[i], p.radius[i], p.mass[i], p.fixed[i] != 0);
          const std::size_t k = tiled.size() - 1;
          tiled.vx[k] = p.vx[i], tiled.vy[k] = p.vy[i], tiled.vz[k] = p.vz[i];
          tiled.wx[k] = p.wx[i], tiled.wy[k] = p.wy[i], tiled.wz[k] = p.wz[i];
        }
      }
    }
    box.lx *= 2.0;
    box.ly *= 2.0;
    return tiled;
  }
  if (x.start == "spread") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> diameter(0.7, 1.3);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] *= 1.3, p.y[i] *= 1.3, p.z[i] *= 1.3;
      const double d = diameter(rng);
      p.radius[i] = d / 2.0;
      p.mass[i] = d * d * d;  // density 6/pi, mass 1 at d = 1
    }
    box.lx *= 1.3;
    box.ly *= 1.3;
    box.lz *= 1.3;
  }
  return p;
}

}  // namespace

TEST(StabilityExtremes, EveryExtremeRunsFiniteWithItsBalanceClosed) {
  std::vector<Extreme> extremes;
  const auto add = [&](std::string name, auto edit) {
    Extreme x;
    x.name = std::move(name);
    edit(x);
    extremes.push_back(x);
  };
  add("kn 2e3", [](Extreme& x) { x.kn = 2e3; });
  add("kn 2e7", [](Extreme& x) { x.kn = 2e7; });
  add("e_n 0.1", [](Extreme& x) { x.restitution = 0.1; });
  add("e_n 1", [](Extreme& x) { x.restitution = 1.0; });
  add("mu 0", [](Extreme& x) { x.mu = 0.0; });
  add("mu 1", [](Extreme& x) { x.mu = 1.0; });
  add("theta 0", [](Extreme& x) { x.theta = 0.0; });
  add("theta 45", [](Extreme& x) { x.theta = 45.0; });
  add("sigma 0.3", [](Extreme& x) { x.start = "spread"; });
  add("t_c/dt 5", [](Extreme& x) { x.stepsPerCollision = 5.0; });
  add("t_c/dt 500", [](Extreme& x) { x.stepsPerCollision = 500.0; x.steps = 3000; });
  add("N 100", [](Extreme& x) { x.start = "small"; x.steps = 20000; });
  add("N 128000", [](Extreme& x) { x.start = "tiled"; x.steps = 300; });
  for (const Extreme& x : extremes) {
    Box box;
    Particles p = startFor(x, box);
    double lightest = 1e300;
    for (std::size_t i = 0; i < p.size(); ++i) lightest = std::min(lightest, p.mass[i]);
    EngineConfig config;
    config.contact = paperContact(x.kn, x.restitution, x.mu);
    config.dt = chooseTimeStep(config.contact, lightest, std::nullopt, x.stepsPerCollision).dt;
    config.gravity = chuteGravity(x.theta);
    config.threads = 2;
    config.energyAudit = true;
    Engine engine(std::move(p), box, config);
    engine.run(x.steps);
    const EnergyLedger l = engine.energyLedger();
    const double relative = std::abs(l.residual()) / l.scale();
    const double ofFlow = std::abs(l.residual()) / l.throughput();
    std::printf("%-11s %6lld steps: gravity %9.4g dashpots %9.4g tangential %9.4g kinetic %9.4g residual %9.2e "
                "(%.1e of the flow, %.1e with the stock), deepest overlap %.3g d\n",
                x.name.c_str(), static_cast<long long>(x.steps), l.gravity, l.normalDamping, l.tangential, l.kinetic,
                l.residual(), ofFlow, relative, l.maxOverlap);
    EXPECT_TRUE(std::isfinite(l.kinetic) && std::isfinite(l.residual())) << x.name;
    EXPECT_LT(relative, 0.01) << x.name;  // the watchdog's criterion
    EXPECT_LT(ofFlow, 0.01) << x.name;    // and against the energy that flowed alone
    EXPECT_GT(l.normalDamping + std::abs(l.tangential), 0.0) << x.name;  // the grains collided
  }
}

// The bed observer at a stride: the engine observed every k-th step (the steps between fused, the same bits as
// every step observed), the observer's averages over the observed steps (free fall: analytic), and the stride
// rule (at least 10 observations per collision time and 8 per sampling interval), and a tall bed's sums (the
// same on any thread count, its scratch linear in the grains).

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "core/engine.hpp"
#include "core/observables.hpp"
#include "core/packing.hpp"

using namespace booming::core;

namespace {

EngineConfig packingConfig() {
  EngineConfig config;
  config.contact = paperContact(2e4, 0.7, 0.5);
  config.gravity = Eigen::Vector3d(0.3, 0.0, -1.0);
  config.dt = chooseTimeStep(config.contact, 0.6).dt;
  config.skin = 0.1;
  config.threads = 2;
  return config;
}

void expectSameState(const Particles& a, const Particles& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.id[i], b.id[i]);
    ASSERT_EQ(a.x[i], b.x[i]);
    ASSERT_EQ(a.z[i], b.z[i]);
    ASSERT_EQ(a.vx[i], b.vx[i]);
    ASSERT_EQ(a.vz[i], b.vz[i]);
    ASSERT_EQ(a.wy[i], b.wy[i]);
  }
}

}  // namespace

TEST(ObservedRun, ObservesEveryKthStepCountedBackFromTheLastWithTheSameBits) {
  Box box;
  const Particles start = makeDensePeriodicPacking(6, 0.97, 0.12, 0.6, 7, box);
  Engine strided(start, box, packingConfig());
  Engine everyStep(start, box, packingConfig());
  Engine bare(start, box, packingConfig());
  std::vector<std::int64_t> seen, all;
  strided.run(23, 5, [&](const Engine& e) { seen.push_back(e.stepCount()); });
  everyStep.run(23, [&](const Engine& e) { all.push_back(e.stepCount()); });
  bare.run(23);
  EXPECT_EQ(seen, (std::vector<std::int64_t>{3, 8, 13, 18, 23}));
  EXPECT_EQ(all.size(), 23u);
  expectSameState(strided.particles(), everyStep.particles());
  expectSameState(strided.particles(), bare.particles());
  // A multiple of the stride: the first observation after a whole stride.
  seen.clear();
  strided.run(10, 5, [&](const Engine& e) { seen.push_back(e.stepCount()); });
  EXPECT_EQ(seen, (std::vector<std::int64_t>{28, 33}));
}

TEST(BedObserver, AveragesAFreeFallOverTheObservedStepsOnly) {
  // Grains far apart falling from rest under g = -z: after s steps of velocity Verlet vz = -s dt exactly (up to
  // rounding), so the sample's mean vz over the steps observed is -dt times the mean of their step numbers, and
  // the kinetic energy per grain the mean of (s dt)^2 / 2. A fixed grain takes no part.
  Particles p;
  for (int k = 0; k < 4; ++k) p.add(k, 2.0 + 4.0 * k, 5.0, 10.5 + 3.0 * k, 0.5, 1.0, false);
  p.add(4, 18.0, 5.0, 0.5, 0.5, 1.0, true);
  Box box;
  EngineConfig config = packingConfig();
  config.gravity = Eigen::Vector3d(0.0, 0.0, -1.0);
  config.dt = 1e-3;
  Engine engine(p, box, config);
  BedObserver observer(engine.particles(), 1.0);
  observer.setStride(5);
  engine.run(23, 5, [&](const Engine& e) { observer.accumulate(e); });
  const BedSample s = observer.take();
  const double steps[] = {3, 8, 13, 18, 23};
  double vz = 0.0, ke = 0.0;
  for (double k : steps) {
    vz += -k * config.dt / 5.0;
    ke += 0.5 * (k * config.dt) * (k * config.dt) / 5.0;
  }
  EXPECT_NEAR(s.vzBed, vz, 1e-12);
  EXPECT_NEAR(s.keTranslational, ke, 1e-12);
  EXPECT_NEAR(s.vxBed, 0.0, 1e-15);
  // The top layer (above the surface, the 99th percentile height, minus 1 d) holds the two highest grains; the
  // bin of the lowest (z = 10.5) holds it alone; both means are the same vz.
  EXPECT_NEAR(s.vzTop, vz, 1e-12);
  ASSERT_GT(s.vzLayers.size(), 10u);
  EXPECT_NEAR(s.vzLayers[10], vz, 1e-12);
  EXPECT_EQ(s.vzLayers[9], 0.0);
}

TEST(BedObserver, StrideKeepsTenObservationsPerCollisionAndEightPerSample) {
  EXPECT_EQ(observerStride(50.0, 88), 5);   // the default accuracy: t_c / dt = 50, 88 steps per sample
  EXPECT_EQ(observerStride(20.0, 35), 2);   // draft
  EXPECT_EQ(observerStride(200.0, 352), 20);  // reference
  EXPECT_EQ(observerStride(50.0, 16), 2);   // a short sampling interval: 8 observations in it
  EXPECT_EQ(observerStride(12.0, 1000), 1);  // a coarse step: every step
  EXPECT_EQ(observerStride(50.0, 1), 1);
}

TEST(BedObserver, ATallBedSumsTheSameOnAnyThreadCountWithScratchLinearInItsGrains) {
  // 100,000 grains strewn over 2000 d of height (about 2002 bins of 1 d): in chunks of 2048 grains the
  // observer's per-chunk bins held 49 x 2 x 20 doubles per bin, 314 bytes a grain; in chunks of 16 grains per bin
  // (4 chunks, summed on 2 threads) 30. Each bin's mean vz is the mean of its grains' vz (brute force), and one
  // thread and two give the same bits.
  Particles p;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> sum(2002, 0.0), count(2002, 0.0);
  for (int k = 0; k < 100000; ++k) {
    const double z = 0.5 + 1999.0 * unit(rng);
    p.add(k, 20.0 * unit(rng), 10.0 * unit(rng), z, 0.5, 1.0, false);
    p.vz[static_cast<std::size_t>(k)] = unit(rng) - 0.5;
    sum[static_cast<std::size_t>(z)] += p.vz[static_cast<std::size_t>(k)];
    count[static_cast<std::size_t>(z)] += 1.0;
  }
  BedObserver one(p, 1.0), two(p, 1.0);
  one.setCellArea(200.0);
  two.setCellArea(200.0);
  ASSERT_GE(one.layers(), 2001u);
  one.accumulate(p, 1);
  two.accumulate(p, 2);
  EXPECT_LE(one.scratchBytes(), 44u * p.size());
  const BedSample a = one.take(), b = two.take();
  ASSERT_EQ(a.vzLayers.size(), one.layers());
  for (std::size_t bin = 0; bin < 2000; ++bin) {
    ASSERT_EQ(a.vzLayers[bin], b.vzLayers[bin]) << bin;
    ASSERT_EQ(a.phiLayers[bin], b.phiLayers[bin]) << bin;
    if (count[bin] > 0.0) {
      ASSERT_NEAR(a.vzLayers[bin], sum[bin] / count[bin], 1e-12) << bin;
    }
  }
  EXPECT_EQ(a.vzBed, b.vzBed);
  EXPECT_EQ(a.keTranslational, b.keTranslational);
}

// The bed's analysis on a run made in the test, not read from files: a bed of ten layers whose layers all
// ring at one known tone with the quarter wave's shape, after a flow that stops at a known time. The analysis
// finds the tone, the flow's stop, the kinetic energy at twice the tone, the bottom and top layers in phase,
// the shape, and the window asked for; it refuses a window after a stop that never came and a series that
// lacks an observable it needs.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/bed_modes.hpp"
#include "core/protocol.hpp"
#include "io/errors.hpp"
#include "scene/scene.hpp"

namespace booming::analysis {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 0.02;        // sample interval, sqrt(d/g)
constexpr std::size_t kRows = 4096;
constexpr double kStop = 20.0;      // the flow stops here, sqrt(d/g)
constexpr double kAmplitude = 0.01; // of vz_bed, sqrt(gd)
constexpr std::size_t kBins = 14;   // layer bins of 1 d: the base's (0), ten filled (1..10), empty above

struct SyntheticRun {
  io::RunRecord run;
  double tone = 0.0;  // sqrt(g/d)
};

io::SeriesColumn column(std::size_t columns) {
  io::SeriesColumn c;
  c.columns = columns;
  for (std::size_t k = 0; k < kRows; ++k) c.time.push_back(kDt * static_cast<double>(k));
  c.value.assign(kRows * columns, 0.0);
  return c;
}

// A 4 x 4 d bed: a fixed layer of grains at z = 0.5 (its top at 1 d) and ten mobile layers above (their tops
// up to 11 d); kn = 2e4 mg/d, linear springs, so the chain model sits at sqrt(kn) / (4 nL) = 3.54 sqrt(g/d).
SyntheticRun makeRun(bool withProfiles = true) {
  SyntheticRun s;
  scene::Scene scene;
  scene.law = core::NormalLaw::Hooke;
  scene.kn = 2e4;
  scene.layerWidth = 1.0;
  s.run.dir = "synthetic";
  s.run.state.scene = scene::toToml(scene);
  s.run.state.box = core::Box{4.0, 4.0, 0.0};
  std::int64_t id = 0;
  for (int layer = 0; layer <= 10; ++layer) {
    for (int i = 0; i < 16; ++i) {
      s.run.state.particles.add(++id, 0.5 + i % 4, 0.5 + i / 4, 0.5 + layer, 0.5, 1.0, layer == 0);
    }
  }
  const double chain = core::chainModeFrequency(scene::parseScene(s.run.state.scene, "synthetic").contact(), 10.0);
  s.tone = 0.9 * chain;

  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02 * kAmplitude);
  io::SeriesColumn vz = column(1), vx = column(1), ke = column(1), layers = column(kBins);
  io::SeriesColumn vxLayers = column(kBins), phi = column(kBins), temperature = column(kBins);
  for (std::size_t k = 0; k < kRows; ++k) {
    const double t = vz.time[k];
    const double swing = std::sin(2.0 * kPi * s.tone * t);
    vz.value[k] = kAmplitude * swing + noise(rng);
    vx.value[k] = t < kStop ? 0.5 : 1e-3;
    ke.value[k] = 0.5 * vz.value[k] * vz.value[k];
    for (std::size_t b = 1; b <= 10; ++b) {
      const double z = static_cast<double>(b) + 0.5;
      const double shape = std::sin(0.5 * kPi * (z - 1.0) / 10.0);
      layers.value[k * kBins + b] = kAmplitude * shape * swing + noise(rng);
      vxLayers.value[k * kBins + b] = vx.value[k] * shape;
      phi.value[k * kBins + b] = 0.6;
      temperature.value[k * kBins + b] = 1e-4;
    }
  }
  s.run.series = {{"vz_bed", vz}, {"vx_bed", vx}, {"ke_translational", ke}, {"vz_layers", layers}};
  if (withProfiles) {
    s.run.series.insert({{"vx_layers", vxLayers}, {"phi_layers", phi}, {"temperature_layers", temperature}});
  }
  return s;
}

TEST(BedModes, FindsTheToneOfARunMadeInTheTest) {
  const SyntheticRun s = makeRun();
  const BedModeReport r = analyseBed(s.run);
  EXPECT_NEAR(r.layers, 10.0, 1e-12);
  EXPECT_NEAR(r.chainFrequency, s.tone / 0.9, 1e-9);
  EXPECT_EQ(r.samples, kRows);
  EXPECT_NEAR(r.refinedFrequency, s.tone, 0.005 * s.tone);
  EXPECT_NEAR(r.peakFrequency, s.tone, r.resolution);
  EXPECT_GT(r.peakRatio, 100.0);
  EXPECT_NEAR(r.amplitude, kAmplitude, 0.03 * kAmplitude);
  // KE ~ vz^2 of a vibration about rest swings at twice the tone.
  EXPECT_NEAR(r.keOverVz, 2.0, 0.02);
}

TEST(BedModes, FindsWhenTheFlowStopped) {
  const BedModeReport r = analyseBed(makeRun().run);
  EXPECT_NEAR(r.stopTime, kStop, kDt);
  EXPECT_GE(r.stopTime, kStop);
}

TEST(BedModes, BottomAndTopLayersRingInPhaseWithTheQuarterWave) {
  const BedModeReport r = analyseBed(makeRun().run);
  // The filled bins are 1..10; the lowest and highest of them are left out.
  EXPECT_EQ(r.bottomLayer, 2u);
  EXPECT_EQ(r.topLayer, 9u);
  EXPECT_GT(r.coherence, 0.95);
  EXPECT_NEAR(r.baseHeight, 1.0, 1e-12);
  EXPECT_NEAR(r.surfaceHeight, 11.0, 1e-12);
  ASSERT_EQ(r.modeShape.size(), 8u);
  for (const auto& l : r.modeShape) EXPECT_NEAR(l.phase, 0.0, 5.0) << "layer at z = " << l.z;
  EXPECT_LT(r.modeShapeDeviation, 0.05);
}

TEST(BedModes, AnalysesTheWindowAskedFor) {
  AnalysisWindow window;
  window.afterStop = 2.0;
  window.length = 40.0;
  const BedModeReport r = analyseBed(makeRun().run, window);
  EXPECT_GE(r.from, r.stopTime + 2.0);
  EXPECT_LT(r.from, r.stopTime + 2.0 + kDt);
  EXPECT_NEAR(static_cast<double>(r.samples) * kDt, 40.0, kDt);
  EXPECT_EQ(r.time.size(), r.samples);
}

TEST(BedModes, AveragesTheDepthProfilesOverTheWindow) {
  const BedModeReport r = analyseBed(makeRun().run);
  ASSERT_GE(r.profiles.size(), 11u);
  EXPECT_NEAR(r.profiles[5].phi, 0.6, 1e-12);
  EXPECT_FALSE(r.stressBalance.measured);  // the series holds no stress
  EXPECT_TRUE(analyseBed(makeRun(false).run).profiles.empty());  // a series written before the profiles
}

TEST(BedModes, RefusesAWindowAfterAStopThatNeverCame) {
  SyntheticRun s = makeRun();
  for (double& v : s.run.series["vx_bed"].value) v = 0.5;
  AnalysisWindow window;
  window.afterStop = 2.0;
  EXPECT_THROW(analyseBed(s.run, window), std::runtime_error);
}

TEST(BedModes, RefusesASeriesWithoutTheBedsVelocity) {
  SyntheticRun s = makeRun();
  s.run.series.erase("vz_bed");
  EXPECT_THROW(analyseBed(s.run), io::FormatError);
}

}  // namespace
}  // namespace booming::analysis

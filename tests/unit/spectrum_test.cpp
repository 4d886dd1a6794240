// Spectra against known signals: a sine's peak lands in its bin and towers over white noise; the PSD
// integrates to the variance (Parseval); coherence is 1 for two scaled copies of a signal and small for
// independent noise; power shares see an offset and a drift only when the segments are not detrended.

#include <numbers>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "analysis/spectrum.hpp"

namespace booming::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> noise(std::size_t n, double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = normal(rng);
  return x;
}

TEST(Spectrum, SineStandsOutOfNoiseAtItsFrequency) {
  const double dt = 0.0025;
  const double f = 5.4;
  std::vector<double> x = noise(16384, 0.1, 1);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += std::sin(2.0 * kPi * f * dt * static_cast<double>(i));
  const Spectrum s = welch(x, dt, segmentLengthFor(x.size()));
  EXPECT_GE(s.segments, 8u);
  const Peak p = findPeak(s, 1.0, 30.0);
  EXPECT_NEAR(p.frequency, f, s.resolution);
  EXPECT_GT(p.ratio, 1000.0);
}

TEST(Spectrum, DensityIntegratesToTheVariance) {
  const std::vector<double> x = noise(32768, 0.3, 2);
  const Spectrum s = welch(x, 0.01, 1024);
  double integral = 0.0;
  for (double p : s.power) integral += p * s.resolution;
  EXPECT_NEAR(integral, 0.09, 0.09 * 0.03);
}

TEST(Spectrum, CoherenceSeparatesSharedFromIndependentSignals) {
  const std::size_t n = 16384;
  const double dt = 0.0025;
  std::vector<double> a = noise(n, 0.05, 3), b = noise(n, 0.05, 4);
  for (std::size_t i = 0; i < n; ++i) {
    const double shared = std::sin(2.0 * kPi * 4.0 * dt * static_cast<double>(i));
    a[i] += shared;
    b[i] += 0.3 * shared;
  }
  const std::size_t segment = segmentLengthFor(n, 16);
  const Spectrum s = welch(a, dt, segment);
  const Peak p = findPeak(s, 1.0, 30.0);
  const std::vector<double> c = coherence(a, b, dt, segment);
  EXPECT_GT(c[p.index], 0.99);
  const std::vector<double> independent = coherence(noise(n, 1.0, 5), noise(n, 1.0, 6), dt, segment);
  double mean = 0.0;
  for (double v : independent) mean += v / static_cast<double>(independent.size());
  EXPECT_LT(mean, 0.2);  // about 1 / segments for independent noise
}

TEST(Spectrum, PowerSharesCountADriftOnlyWhenNotDetrended) {
  // A sine of power 0.5 on an offset of 1 (power 1) and a ramp: detrended segments see the sine alone; kept,
  // the offset and the ramp hold most of the power, at the lowest frequencies.
  const double dt = 1.0 / 48000.0;
  std::vector<double> x(65536);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = dt * static_cast<double>(i);
    x[i] = 1.0 + 0.5 * t + std::sin(2.0 * kPi * 1000.0 * t);
  }
  const Spectrum detrended = welch(x, dt, 16384);
  const Spectrum kept = welch(x, dt, 16384, Detrend::None);
  EXPECT_GT(powerShare(detrended, 1000.0 / 1.4, 1400.0), 0.999);
  EXPECT_LT(powerShare(detrended, 0.0, 100.0), 1e-3);
  EXPECT_GT(powerShare(kept, 0.0, 100.0), 0.6);
  EXPECT_NEAR(powerShare(kept, 0.0, 100.0) + powerShare(kept, 100.0, 1e9), 1.0, 1e-12);
  EXPECT_NEAR(powerShare(kept, 1000.0 / 1.4, 1400.0), 1.0 - powerShare(kept, 0.0, 100.0), 0.01);
}

TEST(Spectrum, RefusesSegmentsThatDoNotFit) {
  const std::vector<double> x(100, 1.0);
  EXPECT_THROW(welch(x, 0.1, 200), std::invalid_argument);
  EXPECT_THROW(welch(x, 0.0, 16), std::invalid_argument);
  const Spectrum s = welch(x, 0.1, 16);
  EXPECT_THROW(findPeak(s, 100.0, 200.0), std::invalid_argument);
}

TEST(PeakTrack, FollowsADriftingTone) {
  // A tone whose frequency rises linearly from 4 to 6 over 40 time units (phase = 2 pi (4 t + t^2 / 40)):
  // the track, over windows of +-2 units, is the instantaneous frequency within 1%.
  const double dt = 0.0025;
  std::vector<double> t, x;
  for (double s = 0.0; s < 40.0; s += dt) {
    t.push_back(s);
    x.push_back(std::sin(2.0 * std::numbers::pi * (4.0 * s + s * s / 40.0)));
  }
  const std::vector<double> at = {5.0, 20.0, 35.0};
  const std::vector<double> track = peakTrack(x, t, at, 2.0, 2.0, 2.0, 10.0, -1.0);
  for (std::size_t k = 0; k < at.size(); ++k) EXPECT_NEAR(track[k], 4.0 + at[k] / 20.0, 0.01 * track[k]) << at[k];
  // Outside the record the fallback stands.
  EXPECT_EQ(peakTrack(x, t, {100.0}, 2.0, 2.0, 2.0, 10.0, -1.0)[0], -1.0);
}

TEST(Spectrogram, ItsRidgeFollowsADriftingToneAndEachColumnHoldsTheVariance) {
  // The same rising tone (4 -> 6 over 40 units): each column's highest bin is the instantaneous frequency at
  // the column's centre within one bin, and a column's PSD sums to the segment's variance (Parseval).
  const double dt = 0.0025;
  std::vector<double> x;
  for (double s = 0.0; s < 40.0; s += dt) x.push_back(std::sin(2.0 * std::numbers::pi * (4.0 * s + s * s / 40.0)));
  const std::size_t n = 1024;
  const Spectrogram g = spectrogram(x, dt, n, n / 4);
  ASSERT_EQ(g.columns(), (x.size() - n) / (n / 4) + 1);
  EXPECT_NEAR(g.resolution, 1.0 / (n * dt), 1e-12);
  const std::size_t bins = g.frequency.size();
  for (std::size_t j = 0; j < g.columns(); ++j) {
    std::size_t best = 1;
    double variance = 0.0;
    for (std::size_t k = 1; k < bins; ++k) {
      if (g.at(j, k) > g.at(j, best)) best = k;
      variance += g.at(j, k) * g.resolution;
    }
    const double expected = 4.0 + g.time[j] / 20.0;
    EXPECT_NEAR(g.frequency[best], expected, g.resolution) << "column " << j << " at t = " << g.time[j];
    EXPECT_NEAR(variance, 0.5, 0.03) << "column " << j;  // a unit sine's variance, Hann-weighted
  }
  EXPECT_THROW(spectrogram(x, dt, n, 0), std::invalid_argument);
  EXPECT_THROW(spectrogram(std::vector<double>(100, 0.0), dt, n, 8), std::invalid_argument);
}

}  // namespace
}  // namespace booming::analysis

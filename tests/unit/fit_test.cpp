// Power-law fits recover known exponents from noisy synthetic data, with errors that cover the truth as
// often as they should; and the new spectral estimators recover a tone's frequency within 0.1 bin and its
// amplitude within 1% (alone, in noise, beside a second tone), and a known mode shape from cross-spectra.

#include <numbers>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>

#include "analysis/fit.hpp"
#include "analysis/spectrum.hpp"

namespace booming::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(PowerLaw, RecoversKnownExponentsFromNoisyPoints) {
  // f = 0.013 kn^0.5 with 2% scatter over kn = 2e4 .. 2e6 (the paper's law), 200 trials: the exponent's
  // error bar covers 0.5 in about 68% of the trials (within 55..80%), and the mean is 0.5 within 0.005.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  int covered = 0;
  double mean = 0.0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x, y;
    for (double kn = 2e4; kn <= 2e6 * 1.0001; kn *= std::sqrt(10.0)) {
      x.push_back(kn);
      y.push_back(0.013 * std::sqrt(kn) * std::exp(noise(rng)));
    }
    const PowerLaw p = fitPowerLaw(x, y);
    mean += p.exponent / trials;
    covered += std::abs(p.exponent - 0.5) <= p.exponentError;
  }
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_GE(covered, 110);
  EXPECT_LE(covered, 160);
}

TEST(PowerLaw, WeightedByGivenErrors) {
  // Exact points of y = 3 x^-1 with 1% errors: the fit is exact, chi^2 is 0 and the errors come from the
  // given ones (not zero).
  const std::vector<double> x = {1.0, 2.0, 4.0, 8.0}, y = {3.0, 1.5, 0.75, 0.375}, e = {0.03, 0.015, 0.0075, 0.00375};
  const PowerLaw p = fitPowerLaw(x, y, e);
  EXPECT_NEAR(p.exponent, -1.0, 1e-12);
  EXPECT_NEAR(p.prefactor, 3.0, 1e-12);
  EXPECT_GT(p.exponentError, 0.001);
  EXPECT_LT(p.exponentError, 0.02);
  EXPECT_THROW(fitPowerLaw({1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(fitPowerLaw({1.0, 2.0, 3.0}, {1.0, -1.0, 2.0}), std::invalid_argument);
}

TEST(Tone, FrequencyWithinATenthOfABinAndAmplitudeWithinOnePercent) {
  const double dt = 0.0025, f = 5.37, a = 0.02;
  const std::size_t n = 16384;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int variant = 0; variant < 3; ++variant) {  // alone, in noise (0.3 a r.m.s. per sample), with a second tone
    std::vector<double> x(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double t = dt * static_cast<double>(i);
      x[i] = a * std::cos(2.0 * kPi * f * t + 0.4);
      if (variant == 1) x[i] += 0.3 * a * noise(rng);
      if (variant == 2) x[i] += 0.5 * a * std::cos(2.0 * kPi * 11.9 * t);
    }
    const Spectrum s = welch(x, dt, 2048);
    const PeakEstimate e = estimatePeak(x, dt, 1.0, 8.0);
    EXPECT_NEAR(e.frequency, f, 0.1 * s.resolution) << variant;
    EXPECT_LT(e.uncertainty, 0.1 * s.resolution) << variant;
    const SinusoidFit fit = fitSinusoid(x, dt, e.frequency);
    EXPECT_NEAR(fit.amplitude, a, 0.01 * a) << variant;
    EXPECT_NEAR(fit.phase, 0.4, 0.05) << variant;
    // Band r.m.s. of a pure tone: a / sqrt(2).
    if (variant == 0) {
      EXPECT_NEAR(bandRms(s, 0.8 * f, 1.2 * f), a / std::sqrt(2.0), 0.02 * a);
    }
  }
}

TEST(ModeShape, CrossSpectraRecoverAKnownProfileAndPhase) {
  // Ten layers moving as sin(pi z / 2H) cos(2 pi f t) with the bottom four lagging by 20 degrees, plus
  // independent noise: against the top layer, each layer's amplitude ratio and phase come back.
  const double dt = 0.0025, f = 5.0;
  const std::size_t n = 20000, layers = 10;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<std::vector<double>> v(layers, std::vector<double>(n));
  for (std::size_t k = 0; k < layers; ++k) {
    const double shape = std::sin(kPi * (static_cast<double>(k) + 0.5) / (2.0 * layers));
    const double lag = k < 4 ? -20.0 * kPi / 180.0 : 0.0;
    for (std::size_t i = 0; i < n; ++i) v[k][i] = shape * std::cos(2.0 * kPi * f * dt * static_cast<double>(i) + lag) + noise(rng);
  }
  const double top = std::sin(kPi * 9.5 / 20.0);
  for (std::size_t k = 0; k < layers; ++k) {
    const CrossSpectrum c = crossSpectrum(v[k], v[layers - 1], dt, 2048);
    std::size_t bin = 0;
    for (std::size_t b = 1; b < c.frequency.size(); ++b) {
      if (std::abs(c.frequency[b] - f) < std::abs(c.frequency[bin] - f)) bin = b;
    }
    const std::complex<double> h = c.xy[bin] / c.yy[bin];
    const double want = std::sin(kPi * (static_cast<double>(k) + 0.5) / 20.0) / top;
    EXPECT_NEAR(std::abs(h), want, 0.03) << k;
    EXPECT_NEAR(std::arg(h) * 180.0 / kPi, k < 4 ? -20.0 : 0.0, 3.0) << k;
  }
}

}  // namespace
}  // namespace booming::analysis

// The mode filter's band-pass: unit gain and zero phase at its centre (forward-backward), the analytic
// attenuation |H|^2 = 1 / (1 + Q^2 (f/f0 - f0/f)^2) away from it, the causal bank equal to the offline
// filter's forward pass, and a clear error when the sampling is too sparse for the centre.

#include <numbers>
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analysis/band_pass.hpp"

namespace booming::analysis {
namespace {

constexpr double kPi = std::numbers::pi;

// Amplitude and phase (radians) of the least-squares sinusoid at f over samples [from, to).
std::pair<double, double> sinusoid(const std::vector<float>& x, double f, double rate, std::size_t from, std::size_t to) {
  double c = 0.0, s = 0.0;
  for (std::size_t k = from; k < to; ++k) {
    const double t = static_cast<double>(k) / rate;
    c += x[k] * std::cos(2.0 * kPi * f * t);
    s += x[k] * std::sin(2.0 * kPi * f * t);
  }
  const double n = static_cast<double>(to - from);
  return {2.0 * std::hypot(c, s) / n, std::atan2(-s, c)};
}

TEST(BandPass, PassesItsCentreUnchangedAndAttenuatesAwayFromIt) {
  const double rate = 40.0, f0 = 5.6, bandwidth = 0.3 * f0, q = f0 / bandwidth;
  const BandPassDesign d = designBandPass(f0, bandwidth, rate);
  EXPECT_NEAR(bandPassGain(d, f0, rate), 1.0, 1e-9);
  for (double f : {0.5 * f0, 0.8 * f0, 1.25 * f0, 2.0 * f0}) {
    // The bilinear transform warps frequencies: compare with the analog prototype at the warped frequency.
    const double warped = rate / kPi * std::tan(kPi * f / rate), warped0 = rate / kPi * std::tan(kPi * f0 / rate);
    const double analog = 1.0 / std::sqrt(1.0 + q * q * std::pow(warped / warped0 - warped0 / warped, 2));
    EXPECT_NEAR(bandPassGain(d, f, rate), analog, 1e-6 * analog) << f;
  }
  // Zero phase and gain |H|^2 offline, in the middle of a long record (away from the edges' transients).
  for (double f : {f0, 1.5 * f0}) {
    std::vector<float> x(4000);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = static_cast<float>(std::cos(2.0 * kPi * f * k / rate + 0.3));
    filterForwardBackward(d, x, 1);
    const auto [amplitude, phase] = sinusoid(x, f, rate, 1000, 3000);
    EXPECT_NEAR(amplitude, std::pow(bandPassGain(d, f, rate), 2), 2e-3) << f;
    EXPECT_NEAR(phase, 0.3, 1e-2) << f;
  }
}

TEST(BandPass, TheCausalBankIsTheForwardPassPerChannel) {
  const double rate = 40.0;
  const BandPassDesign d = designBandPass(6.0, 2.0, rate);
  std::vector<float> two(2 * 200);
  for (std::size_t k = 0; k < 200; ++k) {
    two[2 * k] = static_cast<float>(std::sin(0.9 * k));
    two[2 * k + 1] = static_cast<float>(std::cos(0.2 * k) + 0.1 * k);
  }
  std::vector<float> single(200);
  for (std::size_t k = 0; k < 200; ++k) single[k] = two[2 * k + 1];
  BandPassBank bank(2), one(1);
  bank.setDesign(d);
  one.setDesign(d);
  for (std::size_t k = 0; k < 200; ++k) {
    bank.step(&two[2 * k]);
    one.step(&single[k]);
    EXPECT_EQ(two[2 * k + 1], single[k]);
  }
}

TEST(BandPass, RefusesACentreAboveTheSamplingLimit) {
  EXPECT_THROW(designBandPass(20.0, 2.0, 40.0), std::invalid_argument);
  EXPECT_THROW(designBandPass(5.0, 0.0, 40.0), std::invalid_argument);
}

}  // namespace
}  // namespace booming::analysis

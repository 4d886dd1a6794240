// The paper's Hertz estimate and scaling laws against the paper's equations evaluated here independently:
// K = 2.34e4 m^(2/3) for glass (1.86e4 with the two-sphere prefactor), kn d/mg = 5.4e7 at nL = 500 and
// d = 200 um, an overlap of 2.76 nm; frequencies carried by f ~ sqrt(kn) / nL.

#include <numbers>
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/hertz.hpp"

namespace booming::analysis {
namespace {

TEST(Hertz, ThePapersNumbersForGlass) {
  const Material glass;  // E = 50 GPa, nu = 0.2, rho = 2400 kg/m^3, g = 10 m/s^2
  const double pi = std::numbers::pi;
  const double expectedK = 1.5 * std::pow(2.0 * std::sqrt(2.0) * 50e9 / (pi * 0.96 * 2400.0 * 10.0), 2.0 / 3.0);
  const double k = hertzK(glass);
  EXPECT_NEAR(k, expectedK, 1e-9 * expectedK);
  EXPECT_NEAR(k, 2.34e4, 0.005e4);
  EXPECT_NEAR(hertzK(glass, HertzContact::SphereSphere), 1.86e4, 0.005e4);
  const double kn = hertzStiffness(k, 500.0, 200e-6);
  EXPECT_NEAR(kn, expectedK * std::cbrt(500.0) / std::pow(200e-6, 2.0 / 3.0), 1e-6 * kn);
  EXPECT_NEAR(kn, 5.4e7, 0.05e7);
  // Consistency with the paper's Eq. (stiffness-result): kn d/mg = 3/2 nL d / delta.
  const double delta = hertzOverlap(k, 500.0, 200e-6);
  EXPECT_NEAR(delta, 2.76e-9, 0.01e-9);
  EXPECT_NEAR(kn, 1.5 * 500.0 * 200e-6 / delta, 1e-9 * kn);
}

TEST(Hertz, FrequenciesFollowTheScalingLaws) {
  // Four times the stiffness doubles the frequency; twice the depth halves it.
  EXPECT_DOUBLE_EQ(extrapolateFrequency(3.0, 2e5, 10.0, 8e5, 10.0), 6.0);
  EXPECT_DOUBLE_EQ(extrapolateFrequency(3.0, 2e5, 10.0, 2e5, 20.0), 1.5);
  // The teaching demo's numbers: 4.245 at kn 2e5, nL 11.14 -> Hertz glass at nL 500, d 200 um.
  const double target = extrapolateFrequency(4.245, 2e5, 11.14, hertzStiffness(hertzK(Material{}), 500.0, 200e-6), 500.0);
  EXPECT_NEAR(target, 4.245 * std::sqrt(5.4403e7 / 2e5) * 11.14 / 500.0, 1e-3);
}

}  // namespace
}  // namespace booming::analysis

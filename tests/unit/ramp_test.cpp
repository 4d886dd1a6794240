// The protocol's stiffness ramp (run/ramp.hpp), as the runner's ramp stage uses it.
#include <gtest/gtest.h>

#include <cmath>

#include "run/ramp.hpp"

namespace booming::run {
namespace {

TEST(Ramp, SubStagesAreGeometricAtMostTheFactorApartAndEndAtTheTarget) {
  const RampPlan plan = planRamp(2e3, 2e5, 5.0, 0.25);
  EXPECT_EQ(plan.parts, static_cast<std::int64_t>(std::ceil(std::log(100.0) / std::log(kRampFactor))));  // 95 > 20
  double before = plan.from;
  for (std::int64_t part = 0; part < plan.parts; ++part) {
    const double kn = plan.knOf(part);
    EXPECT_GT(kn, before);
    EXPECT_LE(kn / before, kRampFactor * (1.0 + 1e-12));
    before = kn;
  }
  EXPECT_NEAR(plan.knOf(plan.parts - 1), 2e5, 1e-9 * 2e5);
}

TEST(Ramp, ALongRampHasSubStagesNoLongerThanAsked) {
  const RampPlan plan = planRamp(2e4, 2.2e4, 10.0, 0.25);  // a small change over a long time: 40 sub-stages
  EXPECT_EQ(plan.parts, 40);
  EXPECT_LE(plan.time / static_cast<double>(plan.parts), 0.25);
}

TEST(Ramp, DownwardsAndStandingStill) {
  const RampPlan down = planRamp(2e5, 2e3, 1.0, 0.25);
  EXPECT_EQ(down.parts, static_cast<std::int64_t>(std::ceil(std::log(100.0) / std::log(kRampFactor))));
  EXPECT_LT(down.knOf(0), 2e5);
  EXPECT_GE(down.knOf(0), 2e5 / kRampFactor * (1.0 - 1e-12));
  const RampPlan still = planRamp(2e4, 2e4, 0.0, 0.25);  // nothing to do: one sub-stage at the same kn
  EXPECT_EQ(still.parts, 1);
  EXPECT_DOUBLE_EQ(still.knOf(0), 2e4);
}

}  // namespace
}  // namespace booming::run

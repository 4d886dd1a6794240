// The protocol's stiffness ramp (run/ramp.hpp), as the runner's ramp stage and the explorer's steering use it.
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

// The explorer's rate, a factor 1.25 per 0.25 sqrt(d/g), as a ramp of sub-stages of one sampling interval
// (run/live_run.cpp): each sub-stage changes kn by no more than 1.25^(interval / 0.25).
TEST(Ramp, TheExplorersRateInSubStagesOfOneSamplingInterval) {
  const double interval = 0.0025, from = 2e4, to = 2e6;
  const double time = 0.25 * std::log(to / from) / std::log(1.25);
  const RampPlan plan = planRamp(from, to, time, interval);
  EXPECT_NEAR(plan.time / static_cast<double>(plan.parts), interval, 1e-3 * interval);
  EXPECT_LE(plan.knOf(0) / from, std::pow(1.25, interval / 0.25) * (1.0 + 1e-12));
}

}  // namespace
}  // namespace booming::run

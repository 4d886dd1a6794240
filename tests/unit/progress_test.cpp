// The progress bar tells the truth: a stage whose first chunk is slow (lists, caches, files) gets no ETA until
// the rate is measured past it, and then the right one; each bar shows its own unit (engine steps and
// grain-steps, or frames); a log gets a line as soon as the first ETA is known. A fake clock drives it.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "run/progress.hpp"

namespace booming::run {
namespace {

TEST(Progress, RateIsMeasuredAfterTheWarmUp) {
  // 10 steps of warm-up take 3 s, then the engine runs 1000 steps/s.
  RateMeter m;
  m.add(3.0, 10);
  EXPECT_FALSE(m.rate()) << "one report is no rate";
  m.add(3.5, 510);
  EXPECT_FALSE(m.rate()) << "half a second is too short to measure";
  m.add(4.5, 1510);
  ASSERT_TRUE(m.rate());
  EXPECT_NEAR(*m.rate(), 1000.0, 1e-9);
  // 50,000 steps in all: 48.49 s are left (counting the warm-up in, the rate would be 336 steps/s, ETA 144 s).
  EXPECT_NEAR(*m.secondsLeft(50000), 48.49, 1e-9);
  m.add(50.0, 47000);
  EXPECT_NEAR(*m.secondsLeft(50000), 3000.0 / (46990.0 / 47.0), 1e-9);
  EXPECT_NEAR(*m.secondsLeft(40000), 0.0, 1e-12) << "never negative";
}

struct FakeClock {
  double now = 0.0;
  ProgressBar::Clock clock() {
    return [this] { return now; };
  }
};

TEST(Progress, FirstEtaIsRightAndComesAsSoonAsMeasured) {
  FakeClock c;
  std::vector<std::string> lines;
  ProgressBar bar("run", 50000, ProgressUnit::Steps, 2400, c.clock(),
                  [&](const std::string& line, bool) { lines.push_back(line); });
  c.now = 3.0;
  bar.update(10, 0.001);  // the slow first chunk
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("measuring"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find("ETA 1"), std::string::npos) << "no number yet: " << lines[0];
  for (int k = 1; k <= 15; ++k) {
    c.now = 3.0 + 0.1 * k;
    bar.update(10 + 100 * k, 0.001 * k);
  }
  // Within 10% of the total, but the first ETA is printed once the rate spans a second.
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[1].find("ETA 49 s"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("1000 steps/s"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("2.40e+06 grain-steps/s"), std::string::npos) << lines[1];
  c.now = 53.0;
  bar.finish(25.0);
  EXPECT_NE(lines.back().find("done in 53.0 s"), std::string::npos) << lines.back();
  EXPECT_NE(lines.back().find("943 steps/s"), std::string::npos) << "the stage's whole throughput: " << lines.back();
}

TEST(Progress, FramesAreFrames) {
  FakeClock c;
  std::vector<std::string> lines;
  ProgressBar bar("render", 1000, ProgressUnit::Frames, 0, c.clock(),
                  [&](const std::string& line, bool) { lines.push_back(line); });
  for (int k = 1; k <= 100; ++k) {
    c.now = 0.5 + 0.04 * k;
    bar.update(k, 0.025 * k);
  }
  c.now = 40.0;
  bar.finish(25.0);
  ASSERT_GE(lines.size(), 3u);
  for (const auto& line : lines) {
    EXPECT_EQ(line.find("steps"), std::string::npos) << line;
  }
  EXPECT_NE(lines[1].find("25.0 frames/s"), std::string::npos) << lines[1];
  EXPECT_NE(lines.back().find("25.0 frames/s"), std::string::npos) << lines.back();
}

}  // namespace
}  // namespace booming::run

// The explorer's engine steering (run/live_run.hpp) on a small bed prepared by the protocol: kn follows a
// command through the protocol's ramp at no more than a factor 1.25 per 0.25 sqrt(d/g) and lands on it;
// theta is applied at once; a paused bed stands still and a step advances it by one series row.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "run/live_run.hpp"

namespace booming::run {
namespace {

namespace fs = std::filesystem;

scene::Scene smallBed() {
  scene::Scene s = scene::loadScene(scene::resolveScenePath("teaching-demo"));
  for (const char* a : {"grains.count=600", "box.lx=10", "box.ly=5", "pour.time=5", "tilt.time=2", "pour.kn=2e5",
                        "ramp.time=0", "scene.name=live-run-test"}) {
    scene::applyOverride(s, a);
  }
  return s;
}

// Each new snapshot shown to `done` until it says so (or 120 s of wall time pass, a failure).
void follow(LiveRun& bed, LiveSnapshot& snap, const std::function<bool(const LiveSnapshot&)>& done) {
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(120)) << "the bed stopped advancing";
    ASSERT_TRUE(bed.status().error.empty()) << bed.status().error;
    if (!bed.take(snap)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    } else if (done(snap)) {
      return;
    }
  }
}

struct LiveRunTest : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("booming-live-run-" + std::to_string(::getpid()));
  void TearDown() override { fs::remove_all(dir); }
};

TEST_F(LiveRunTest, SteersKnThroughTheProtocolsRampThetaAtOnceAndPausesAndSteps) {
  LiveRun bed(smallBed(), dir / "prepared", 1);
  LiveSnapshot snap;
  follow(bed, snap, [](const LiveSnapshot& s) { return s.sequence > 0; });  // prepared and running
  const double from = snap.kn, to = 4.0 * snap.kn, dtBefore = snap.dt;
  bed.send({LiveCommand::Kind::Stiffness, to});
  bed.send({LiveCommand::Kind::Theta, 12.0});
  double kn = from;
  std::size_t rows = 0;  // series rows since kn last changed
  follow(bed, snap, [&](const LiveSnapshot& s) {
    rows += s.rowTime.size();
    if (s.kn != kn) {
      // Never faster than the explorer's rate, 1.25 per 0.25 sqrt(d/g), in sub-stages of one series row.
      const double allowed = static_cast<double>(rows) * std::log(1.25) * bed.sampleInterval() / 0.25;
      EXPECT_LE(std::log(s.kn / kn), allowed * (1.0 + 1e-9)) << "at t = " << s.time;
      EXPECT_GT(s.kn, kn);
      kn = s.kn;
      rows = 0;
    }
    return s.kn == to;
  });
  EXPECT_EQ(snap.targetKn, to);
  EXPECT_EQ(snap.theta, 12.0);
  EXPECT_LT(snap.dt, dtBefore);  // dt followed kn
  bed.send({LiveCommand::Kind::Pause, 0.0});
  follow(bed, snap, [](const LiveSnapshot& s) { return !s.playing; });
  const double paused = snap.time;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  bed.take(snap);
  EXPECT_EQ(snap.time, paused);
  bed.send({LiveCommand::Kind::Step, 1.0});
  follow(bed, snap, [&](const LiveSnapshot& s) { return s.time > paused; });
  EXPECT_EQ(snap.rowTime.size(), 1u);
  EXPECT_NEAR(snap.time - paused, bed.sampleInterval(), 0.5 * bed.sampleInterval());
}

}  // namespace
}  // namespace booming::run

// The explorer's logic without SDL, a browser or an engine: its state and controls driven through a mock
// backend (scripted input events before given frames; the frames and states it is handed counted) against a
// stand-in bed that records the commands it is sent (polyscope's habit: a mock backend for tests).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "run/live_run.hpp"
#include "ui/explore/backend.hpp"
#include "ui/explore/explorer.hpp"
#include "ui/explore/frame_loop.hpp"
#include "ui/explore/remote_input.hpp"
#include "ui/explore/script.hpp"

namespace booming::ui::explore {
namespace {

// A bed of 4 x 4 x 2 grains that never moves: what the explorer is sent, and what it would show.
class FakeBed : public run::LiveBed {
 public:
  FakeBed() {
    m_scene.name = "fake";
    for (int k = 0; k < 32; ++k) {
      m_snap.x.insert(m_snap.x.end(), {0.5f + static_cast<float>(k % 4), 0.5f + static_cast<float>((k / 4) % 4),
                                       0.5f + static_cast<float>(k / 16)});
      m_snap.v.insert(m_snap.v.end(), {0.1f, 0.0f, 0.01f * static_cast<float>(k % 3)});
      m_snap.fixed.push_back(k < 16 ? 1 : 0);
      m_snap.vzMode.push_back(0.0f);
      m_radius.push_back(0.5);
    }
    m_snap.sequence = 1;
    m_snap.theta = 20.0;
    m_snap.kn = m_snap.targetKn = 2e4;
    m_snap.dt = 1e-3;
    for (int r = 0; r < 128; ++r) {  // a record for the running spectrum: the bed's vz ringing at 4 sqrt(g/d)
      m_snap.rowTime.push_back(r * 0.0025);
      m_snap.rowVz.push_back(1e-3 * std::sin(2.0 * 3.14159265358979 * 4.0 * r * 0.0025));
      m_snap.rowKe.push_back(1e-4);
    }
  }
  void send(const run::LiveCommand& command) override {
    commands.push_back(command);
    if (command.kind == run::LiveCommand::Kind::Theta) m_snap.theta = command.value;
    if (command.kind == run::LiveCommand::Kind::Stiffness) m_snap.targetKn = command.value;
    ++m_snap.sequence;
  }
  bool take(run::LiveSnapshot& into) override {
    if (into.sequence == m_snap.sequence) return false;
    into = m_snap;
    m_snap.rowTime.clear();
    m_snap.rowVz.clear();
    m_snap.rowKe.clear();
    return true;
  }
  run::LiveStatus status() const override {
    run::LiveStatus s;
    s.ready = true;
    s.phase = "running";
    return s;
  }
  // Lockstep: the stand-in reaches the limit at once, as the real bed does in its own time.
  void setLimit(double time) override {
    limits.push_back(time);
    if (std::isfinite(time) && time > m_snap.time) {
      m_snap.time = time;
      ++m_snap.sequence;
    }
  }
  const scene::Scene& scene() const override { return m_scene; }
  core::Box box() const override { return core::Box{4.0, 4.0, 0.0}; }
  std::vector<double> radius() const override { return m_radius; }
  double chainFrequency() const override { return 10.0; }
  double sampleInterval() const override { return 0.0025; }
  double layers() const override { return 1.0; }

  // The last command of a kind, or nullptr.
  const run::LiveCommand* last(run::LiveCommand::Kind kind) const {
    for (auto c = commands.rbegin(); c != commands.rend(); ++c) {
      if (c->kind == kind) return &*c;
    }
    return nullptr;
  }
  std::vector<run::LiveCommand> commands;
  std::vector<double> limits;

 private:
  scene::Scene m_scene;
  run::LiveSnapshot m_snap;
  std::vector<double> m_radius;
};

// Input events handed to the explorer before given frames (0-based); closed after `frames` frames.
class MockBackend : public Backend {
 public:
  explicit MockBackend(std::int64_t frames) : m_frames(frames) {}
  std::map<std::int64_t, std::vector<RemoteEvent>> events;
  std::int64_t pumped = 0, newFrames = 0, presented = 0;
  std::size_t lastFrameBytes = 0;
  std::vector<std::string> states;

  bool pump(Explorer& explorer) override {
    if (pumped >= m_frames) return false;
    for (const RemoteEvent& e : events[pumped]) explorer.input().push(e);
    ++pumped;
    return true;
  }
  void newFrame() override { ++newFrames; }
  void present(const std::vector<std::uint8_t>& rgba) override {
    ++presented;
    lastFrameBytes = rgba.size();
  }
  void publishState(const std::string& json) override { states.push_back(json); }

 private:
  std::int64_t m_frames;
};

RemoteEvent key(const std::string& name) {
  RemoteEvent e;
  e.kind = RemoteEvent::Kind::Key;
  e.scancode = scancodeOf(name);
  return e;
}
RemoteEvent move(float x, float y) {
  RemoteEvent e;
  e.x = x;
  e.y = y;
  return e;
}
RemoteEvent button(RemoteEvent::Kind kind) {
  RemoteEvent e;
  e.kind = kind;
  return e;
}

constexpr int kWidth = 640, kHeight = 360;

struct Fixture : ::testing::Test {
  FakeBed bed;
  Options options;
  RemoteInput input;
  Explorer explorer{bed, options, kWidth, kHeight, input};

  nlohmann::json state() const { return nlohmann::json::parse(explorer.stateJson()); }
  void run(Backend& backend) { runLoop(explorer, {&backend}, LoopOptions{}); }
};

using ExplorerLoop = Fixture;

TEST_F(ExplorerLoop, AsksEveryBackendForInputAndHandsEachEveryFrameUntilOneCloses) {
  MockBackend first(5), second(1000);
  runLoop(explorer, {&first, &second}, LoopOptions{});
  EXPECT_EQ(explorer.frames(), 5);
  EXPECT_EQ(first.pumped, 5);
  EXPECT_EQ(second.pumped, 6);  // asked once more when the first closed
  for (const MockBackend* b : {&first, &second}) {
    EXPECT_EQ(b->presented, 5);
    EXPECT_EQ(b->newFrames, 5);
    EXPECT_EQ(b->lastFrameBytes, static_cast<std::size_t>(4 * kWidth * kHeight));
    ASSERT_FALSE(b->states.empty());
    EXPECT_EQ(nlohmann::json::parse(b->states.front())["scene"], "fake");
  }
  EXPECT_EQ(state()["frames"], 5);
}

TEST_F(ExplorerLoop, KeysPauseTheBedAndTiltIt) {
  MockBackend backend(8);
  backend.events[1] = {key("space")};
  backend.events[3] = {key("right")};
  run(backend);
  ASSERT_NE(bed.last(run::LiveCommand::Kind::Pause), nullptr);
  ASSERT_NE(bed.last(run::LiveCommand::Kind::Theta), nullptr);
  EXPECT_DOUBLE_EQ(bed.last(run::LiveCommand::Kind::Theta)->value, 20.5);
  const nlohmann::json s = state();
  EXPECT_FALSE(s["playing"]);
  EXPECT_NEAR(s["theta"].get<double>(), 20.5, 1e-4);
  EXPECT_NEAR(s["theta_applied"].get<double>(), 20.5, 1e-4);
  EXPECT_EQ(s["last_key"], "right");
  EXPECT_EQ(s["input_events"], 2);
}

TEST_F(ExplorerLoop, ThetaSliderPressedWhere30LiesSetsIt) {
  MockBackend once(2);
  run(once);  // the controls drawn once: the slider's place is known
  ASSERT_TRUE(explorer.slide("theta", 30.0, explorer.frames(), 6));
  MockBackend more(10);
  run(more);
  ASSERT_NE(bed.last(run::LiveCommand::Kind::Theta), nullptr);
  EXPECT_NEAR(bed.last(run::LiveCommand::Kind::Theta)->value, 30.0, 0.3);
  EXPECT_NEAR(state()["theta"].get<double>(), 30.0, 0.3);
  EXPECT_FALSE(explorer.slide("no such slider", 1.0, explorer.frames(), 1));
}

TEST_F(ExplorerLoop, DragOverTheViewOrbitsTheCamera) {
  const float x = static_cast<float>(explorer.composer().panelWidth()) + 20.0f, y = 0.6f * kHeight;
  MockBackend backend(8);
  backend.events[1] = {move(x, y), button(RemoteEvent::Kind::Down)};
  backend.events[2] = {move(x + 50.0f, y)};
  backend.events[3] = {move(x + 100.0f, y)};
  backend.events[4] = {button(RemoteEvent::Kind::Up)};
  run(backend);
  const nlohmann::json camera = state()["camera"];
  EXPECT_NEAR(camera["orbit"].get<double>(), 40.0, 1e-3);  // 0.4 degrees per pixel
  EXPECT_NEAR(camera["elevation"].get<double>(), 0.0, 1e-6);
  EXPECT_EQ(bed.last(run::LiveCommand::Kind::Theta), nullptr);  // the view is no slider
}

TEST_F(ExplorerLoop, KnIsClampedToTheSlidersRangeAndSentAsTheRampsTarget) {
  explorer.setKn(1e9);
  ASSERT_NE(bed.last(run::LiveCommand::Kind::Stiffness), nullptr);
  EXPECT_DOUBLE_EQ(bed.last(run::LiveCommand::Kind::Stiffness)->value, static_cast<double>(2e7f));
  MockBackend backend(2);
  run(backend);
  const nlohmann::json s = state();
  EXPECT_NEAR(s["kn"].get<double>(), 2e7, 1.0);
  EXPECT_NEAR(s["kn_target"].get<double>(), 2e7, 1.0);
  EXPECT_THROW(explorer.setKn(std::nan("")), ExploreError);
}

TEST_F(ExplorerLoop, CameraAndColourKeysChangeTheState) {
  MockBackend backend(8);
  backend.events[1] = {key("3")};
  backend.events[3] = {key("c")};
  backend.events[5] = {key("p")};
  run(backend);
  const nlohmann::json s = state();
  EXPECT_EQ(s["camera"]["preset"], "top");
  EXPECT_EQ(s["colour"], "vx");
  EXPECT_FALSE(s["panel"]);
}

TEST_F(ExplorerLoop, QuitKeyEndsTheLoop) {
  MockBackend backend(1000);
  backend.events[2] = {key("q")};
  run(backend);
  EXPECT_TRUE(explorer.quit());
  EXPECT_LT(explorer.frames(), 10);
}

// A demo script in a file of its own.
std::filesystem::path scriptFile(const std::string& text) {
  const auto path =
      std::filesystem::temp_directory_path() / ("booming-explorer-test-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(path) << text;
  return path;
}

using ExplorerScriptPlayer = Fixture;

TEST_F(ExplorerScriptPlayer, PlaysTheActionsAtTheirFramesWithTheBedInLockstepAndEndsAfterTheLast) {
  const auto path = scriptFile(R"([demo]
fps = 10
seconds = 1.0
sim_per_second = 0.5

[[action]]
at = 0.3
theta = 30

[[action]]
at = 0.5
key = "space"
)");
  const Script script = loadScript(path);
  std::filesystem::remove(path);
  ScriptPlayer player(script, bed, path, "demo.mp4", kWidth, kHeight);
  explorer.setLockstep(script.fps);
  LoopOptions loop;
  loop.frameSeconds = 1.0 / script.fps;
  loop.endOnQuit = false;
  runLoop(explorer, {&player}, loop);
  EXPECT_EQ(explorer.frames(), 10);  // seconds * fps, then the player closes
  ASSERT_NE(bed.last(run::LiveCommand::Kind::Theta), nullptr);
  EXPECT_DOUBLE_EQ(bed.last(run::LiveCommand::Kind::Theta)->value, 30.0);
  ASSERT_NE(bed.last(run::LiveCommand::Kind::Pause), nullptr);
  // 0.05 sqrt(d/g) per frame while playing: frames 0 to 5, the space taken in frame 5.
  ASSERT_EQ(bed.limits.size(), 6u);
  EXPECT_NEAR(bed.limits.back(), 0.30, 1e-12);
  EXPECT_NEAR(explorer.simTime(), 0.30, 1e-12);
  EXPECT_FALSE(state()["playing"]);
}

TEST(ExplorerScript, UnknownActionsAreRefusedByName) {
  const auto path = scriptFile("[demo]\nseconds = 1\n\n[[action]]\nat = 0.5\njump = 3\n");
  try {
    loadScript(path);
    ADD_FAILURE() << "a script with an unknown action was read";
  } catch (const ExploreError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown action 'jump' at 0.5 s"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace booming::ui::explore

#include "ui/explore/explore.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <memory>
#include <thread>
#include <tuple>

#include "io/json.hpp"
#include "io/text_file.hpp"
#include "run/live_run.hpp"
#include "run/stop_request.hpp"
#include "ui/explore/browser.hpp"
#include "ui/explore/explorer.hpp"
#include "ui/explore/frame_loop.hpp"
#include "ui/explore/frame_server.hpp"
#include "ui/explore/script.hpp"
#include "ui/explore/sdl_window.hpp"

namespace booming::ui::explore {

namespace {

void parseSize(const std::string& size, int& width, int& height) {
  try {
    std::tie(width, height) = parseFrameSize(size);
  } catch (const std::invalid_argument& e) {
    throw ExploreError(e.what());
  }
}

scene::Scene sceneOf(const std::string& source, const std::vector<std::string>& overrides) {
  scene::Scene s = scene::loadScene(scene::resolveScenePath(source));
  for (const auto& a : overrides) scene::applyOverride(s, a);
  scene::validate(s, "the scene after --set");
  if (scene::expandSweep(s).size() > 1) throw ExploreError("the scene '" + s.name + "' is a sweep: explore one of its points (--set)");
  return s;
}

int defaultThreads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency() - 1)); }

// Waits for the bed, printing the preparation's progress.
void waitUntilReady(const run::LiveRun& sim) {
  std::string last;
  for (;;) {
    const run::LiveStatus st = sim.status();
    if (st.failure) std::rethrow_exception(st.failure);  // the preparation's own error (and exit code)
    if (!st.error.empty()) throw ExploreError("preparing the bed failed: " + st.error);
    if (st.ready) break;
    const std::string line = fmt::format("explore: {} {:3.0f}%", st.phase, 100.0 * st.fraction);
    if (line != last) {
      fmt::print(stderr, "\r{}", line);
      last = line;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!last.empty()) fmt::print(stderr, "\n");
}

// After a stop signal in the explorer's loop: the records closed, the bed saved where a scene can start from
// it, and the command that does.
[[noreturn]] void stopExplorer(int signal, run::LiveRun& sim, const Explorer& ex, const Options& o,
                               const scene::Scene& s) {
  sim.stop();  // its chunk of steps finished
  const fs::path file = o.output / "stopped" / (s.name + ".h5");
  fs::create_directories(file.parent_path());
  sim.save(file);
  std::string records;
  for (const auto& r : ex.records()) records += (records.empty() ? "" : ", ") + r;
  std::string overrides;
  for (const auto& a : o.overrides) overrides += " --set " + a;
  // Its own scene name: the preparation cached for this scene stays as it is.
  const std::string resume = fmt::format(
      "booming explore {}{} --set start.from=state --set start.file={} --set run.theta={:g} --set contact.kn={:g} "
      "--set scene.name={}-stopped{}",
      o.source, overrides, fs::absolute(file).string(), sim.liveTheta(), sim.liveKn(), s.name,
      o.output == Options{}.output ? std::string() : " -o " + o.output.string());
  throw run::Stopped(signal,
                     fmt::format("{}: the explorer stopped at t = {:.4g} sqrt(d/g) and saved the bed (theta = {:g} degrees, "
                                 "kn = {:g}) in {}{}",
                                 run::signalName(signal), ex.simTime(), sim.liveTheta(), sim.liveKn(), file.string(),
                                 records.empty() ? std::string() : "; its records are closed: " + records),
                     resume);
}

// The video's .json beside it: the command, the script and the explorer's final state.
void writeVideoJson(const fs::path& out, const Options& o, const Script& script, std::int64_t frames, double wallSeconds,
                    const io::Json& state) {
  io::Json sidecar;
  sidecar["video"] = out.filename().string();
  sidecar["script"] = o.script.string();
  sidecar["command"] = "booming explore --script " + o.script.string();
  sidecar["frames"] = frames;
  sidecar["fps"] = script.fps;
  sidecar["simulated_per_video_second"] = io::significant(script.simPerSecond, 6);
  sidecar["wall_seconds"] = io::fixed(wallSeconds, 1);
  sidecar["state"] = state;
  io::writeJsonAtomically(fs::path(out).replace_extension(".json"), sidecar);
}

int runScript(const Options& o) {
  const Script script = loadScript(o.script);
  int width = 0, height = 0;
  parseSize(script.size, width, height);
  scene::Scene s = sceneOf(script.scene, script.overrides);
  const fs::path out = script.output.empty() ? fs::path("recordings/showcase") / (o.script.stem().string() + ".mp4") : script.output;
  if (fs::exists(out) && !o.force) throw ExploreError(out.string() + " exists: pass --force to replace it, or set demo.output");
  // Lockstep: the simulation and the drawing take turns, so the simulation may have every core.
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run::LiveRun sim(s, o.output / "prepared" / s.name, threads);
  sim.setLimit(-std::numeric_limits<double>::infinity());  // held at the prepared state until the first frame
  waitUntilReady(sim);
  Options options = o;
  options.diameter = script.diameter;
  RemoteInput remote;
  Explorer ex(sim, options, width, height, remote);
  ex.setLockstep(script.fps);
  ex.startRecording(out, script.fps, true);
  const auto started = Clock::now();
  ScriptPlayer player(script, sim, o.script, out, width, height);
  LoopOptions loop;
  loop.frameSeconds = 1.0 / script.fps;
  loop.endOnQuit = false;
  runLoop(ex, {&player}, loop);
  ex.stopRecording();
  player.finish(ex.simTime());
  writeVideoJson(out, o, script, player.total(), seconds(started), ex.state());
  if (!o.stateFile.empty()) io::writeTextAtomically(o.stateFile, ex.stateJson());
  fmt::print("wrote {} ({} frames, {:g} s at {} fps, {:g} sqrt(d/g) per second) and its .json\n", out.string(),
             player.total(), script.seconds, script.fps, script.simPerSecond);
  return 0;
}

// The window and/or the browser, until closed, quit, stopped by a signal or --quit-after.
int runInteractive(const Options& o) {
  int width = 0, height = 0;
  parseSize(o.size, width, height);
  const scene::Scene s = sceneOf(o.source, o.overrides);
  const bool window = !o.headless && (o.serve < 0 || o.window);
  if (!window && o.serve < 0) {
    throw ExploreError("--headless needs --serve PORT (a browser view) or --script FILE (a video): nothing would show");
  }
  std::unique_ptr<SdlWindow> win;
  if (window) win = std::make_unique<SdlWindow>(width, height, "booming explore: " + s.name);
  RemoteInput remote;
  std::unique_ptr<FrameServer> server;
  if (o.serve >= 0) {
    server = std::make_unique<FrameServer>(o.bind, o.serve, width, height, remote);
    fmt::print("explore: serving http://{}:{}/ (the frames, and input back from the page)\n", o.bind, server->port());
    std::fflush(stdout);
  }
  const int threads = o.threads > 0 ? o.threads : defaultThreads();
  run::LiveRun sim(s, o.output / "prepared" / s.name, threads);
  waitUntilReady(sim);
  Explorer ex(sim, o, width, height, remote);
  if (win) win->open();
  struct Detach {  // the SDL backend leaves before the explorer's ImGui context does
    SdlWindow* w;
    ~Detach() {
      if (w) w->detachImGui();
    }
  } detach{win.get()};
  std::vector<Backend*> backends;
  if (win) {
    win->attachImGui();
    backends.push_back(win.get());
  }
  std::unique_ptr<Browser> browser;
  if (server) {
    browser = std::make_unique<Browser>(*server, width, height);
    backends.push_back(browser.get());
  }
  const auto started = Clock::now();
  LoopOptions loop;
  loop.quitAfter = o.quitAfter;
  loop.stateFile = o.stateFile;
  runLoop(ex, backends, loop);
  ex.stopRecording();
  const std::string state = ex.stateJson();
  if (!o.stateFile.empty()) io::writeTextAtomically(o.stateFile, state);
  if (const int signal = run::stopSignal()) stopExplorer(signal, sim, ex, o, s);
  fmt::print("explore: {} frames in {:.1f} s, {:.1f} frames/s on average, 5th percentile {:.1f} over the last 60 s\n",
             ex.frames(), seconds(started), ex.fpsMean(), ex.fpsPercentile5());
  return 0;
}

}  // namespace

int explore(const Options& o) {
  run::catchStopSignals();  // TERM, INT, HUP: the records are closed and the bed saved (a preparation checkpointed)
  if (!o.script.empty()) return runScript(o);
  return runInteractive(o);
}

}  // namespace booming::ui::explore

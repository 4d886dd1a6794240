#include "ui/explore/script.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "run/stop_request.hpp"
#include "ui/explore/explore.hpp"
#include "ui/explore/explorer.hpp"

namespace booming::ui::explore {

Script loadScript(const fs::path& path) {
  toml::table t;
  try {
    t = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw ExploreError(fmt::format("{}:{}: {}", path.string(), e.source().begin.line, e.description()));
  }
  Script s;
  const toml::table* demo = t["demo"].as_table();
  if (!demo) throw ExploreError(path.string() + ": a demo script needs a [demo] table (scene, seconds, output, ...)");
  static const std::vector<std::string> demoKeys = {"scene", "set", "size", "fps", "seconds", "sim_per_second", "diameter", "output"};
  for (const auto& [k, v] : *demo) {
    if (std::find(demoKeys.begin(), demoKeys.end(), std::string(k.str())) == demoKeys.end()) {
      throw ExploreError(fmt::format("{}: unknown key demo.{} (known: scene, set, size, fps, seconds, sim_per_second, "
                                     "diameter, output)", path.string(), k.str()));
    }
  }
  s.scene = (*demo)["scene"].value_or(s.scene);
  if (const toml::array* set = (*demo)["set"].as_array()) {
    for (const auto& v : *set) s.overrides.push_back(v.value_or(std::string()));
  }
  s.size = (*demo)["size"].value_or(s.size);
  s.fps = static_cast<int>((*demo)["fps"].value_or(static_cast<std::int64_t>(s.fps)));
  s.seconds = (*demo)["seconds"].value_or(s.seconds);
  s.simPerSecond = (*demo)["sim_per_second"].value_or(s.simPerSecond);
  s.diameter = (*demo)["diameter"].value_or(s.diameter);
  s.output = std::string((*demo)["output"].value_or(std::string()));
  if (!(s.seconds > 0.0) || s.fps < 1 || s.fps > 120 || !(s.simPerSecond > 0.0)) {
    throw ExploreError(path.string() + ": demo.seconds and demo.sim_per_second must be > 0 and demo.fps within 1..120");
  }
  static const std::vector<std::string> actionKeys = {"theta", "kn", "play", "step", "camera", "orbit", "zoom",
                                                      "drag", "click", "slider", "key", "colour", "panel", "controls",
                                                      "caption", "screenshot", "diameter", "listen", "pace"};
  if (const toml::array* actions = t["action"].as_array()) {
    for (const auto& node : *actions) {
      const toml::table* a = node.as_table();
      if (!a || !(*a)["at"].is_number()) throw ExploreError(path.string() + ": every [[action]] needs at = SECONDS");
      ScriptAction action;
      action.at = (*a)["at"].value_or(0.0);
      action.table = *a;
      bool known = false;
      for (const auto& [k, v] : *a) {
        const std::string key(k.str());
        if (key == "at" || key == "over" || key == "value") continue;
        if (std::find(actionKeys.begin(), actionKeys.end(), key) == actionKeys.end()) {
          throw ExploreError(fmt::format("{}: unknown action '{}' at {} s (known: theta, kn, play, step, camera, orbit, "
                                         "zoom, drag, click, slider, key, colour, panel, controls, caption, screenshot, "
                                         "diameter, listen, pace)", path.string(), key, action.at));
        }
        known = true;
      }
      if (!known) throw ExploreError(fmt::format("{}: the action at {} s does nothing", path.string(), action.at));
      s.actions.push_back(action);
    }
  }
  std::stable_sort(s.actions.begin(), s.actions.end(), [](const auto& a, const auto& b) { return a.at < b.at; });
  return s;
}

void applyAction(Explorer& ex, RemoteInput& remote, const ScriptAction& a, int fps, int width, int height) {
  const toml::table& t = a.table;
  const auto frames = static_cast<std::int64_t>(std::llround(t["over"].value_or(0.5) * fps));
  if (auto v = t["theta"].value<double>()) ex.setTheta(*v);
  if (auto v = t["kn"].value<double>()) ex.setKn(*v);
  if (auto v = t["play"].value<bool>()) ex.setPlaying(*v);
  if (auto v = t["step"].value<std::int64_t>()) ex.step(static_cast<int>(*v));
  if (auto v = t["diameter"].value<double>()) ex.setDiameter(*v);
  if (auto v = t["camera"].value<std::string>()) {
    const int p = *v == "side" ? 0 : *v == "oblique" ? 1 : *v == "top" ? 2 : -1;
    if (p < 0) throw ExploreError("camera must be side, oblique or top, not '" + *v + "'");
    ex.setPreset(p);
  }
  if (auto v = t["colour"].value<std::string>()) {
    if (!ex.setColourByName(*v)) throw ExploreError("colour must be vz, vx, speed, height, mobile or mode, not '" + *v + "'");
  }
  if (auto v = t["panel"].value<bool>()) ex.setPanel(*v);
  if (auto v = t["controls"].value<bool>()) ex.setControls(*v);
  if (auto v = t["caption"].value<std::string>()) ex.setCaption(*v);
  if (auto v = t["screenshot"].value<std::string>()) ex.requestScreenshot(*v);
  if (t["listen"].value_or(false)) ex.listen();
  const float viewX = static_cast<float>(ex.composer().panelWidth() + width) * 0.5f, viewY = 0.6f * static_cast<float>(height);
  if (auto v = t["orbit"].value<double>()) {  // a left drag across the view: 0.4 degrees per pixel
    const auto dx = static_cast<float>(*v / 0.4);
    ex.addGesture({ex.frames(), std::max<std::int64_t>(1, frames), viewX - 0.5f * dx, viewY, viewX + 0.5f * dx, viewY, 0});
  }
  if (auto v = t["zoom"].value<double>()) {  // wheel notches over the view
    RemoteEvent move;
    move.x = viewX;
    move.y = viewY;
    remote.push(move);
    RemoteEvent wheel;
    wheel.kind = RemoteEvent::Kind::Wheel;
    wheel.wheel = static_cast<float>(*v);
    remote.push(wheel);
  }
  auto point = [&](const char* key, std::size_t count) {
    std::vector<float> p;
    if (const toml::array* arr = t[key].as_array()) {
      for (const auto& x : *arr) p.push_back(static_cast<float>(x.value_or(0.0)));
    }
    if (p.size() != count) throw ExploreError(fmt::format("{} needs {} numbers (pixels)", key, count));
    return p;
  };
  if (t.contains("drag")) {
    const auto p = point("drag", 4);
    ex.addGesture({ex.frames(), std::max<std::int64_t>(1, frames), p[0], p[1], p[2], p[3], t["button"].value_or(0)});
  }
  if (t.contains("click")) {
    const auto p = point("click", 2);
    ex.addGesture({ex.frames(), 1, p[0], p[1], p[0], p[1], 0});
  }
  if (auto v = t["slider"].value<std::string>()) {
    const double value = t["value"].value_or(0.0);
    if (!ex.slide(*v, value, ex.frames(), frames)) throw ExploreError("slider: no widget named '" + *v + "'");
  }
  if (auto v = t["key"].value<std::string>()) {
    RemoteEvent key;
    key.kind = RemoteEvent::Kind::Key;
    key.scancode = scancodeOf(*v);
    if (key.scancode == 0) throw ExploreError("key: unknown key '" + *v + "'");
    remote.push(key);
  }
}

ScriptPlayer::ScriptPlayer(const Script& script, run::LiveBed& bed, fs::path scriptPath, fs::path video, int width,
                           int height)
    : m_script(script), m_bed(bed), m_scriptPath(std::move(scriptPath)), m_video(std::move(video)), m_width(width),
      m_height(height), m_total(static_cast<std::int64_t>(std::llround(script.seconds * script.fps))),
      m_simPerFrame(script.simPerSecond / script.fps),
      m_progress("demo", m_total, run::ProgressUnit::Frames) {}

bool ScriptPlayer::pump(Explorer& ex) {
  m_explorer = &ex;
  if (!m_started) {
    m_target = ex.simTime();
    m_started = true;
  }
  if (m_frame >= m_total) return false;
  if (const int signal = run::stopSignal()) {
    ex.stopRecording();
    throw run::Stopped(signal,
                       fmt::format("{}: the demo stopped after {} of its {} frames; their video is closed in {}",
                                   run::signalName(signal), m_frame, m_total, m_video.string()),
                       "booming explore --script " + m_scriptPath.string() + " --force (a demo plays from its start)");
  }
  const double now = static_cast<double>(m_frame) / m_script.fps;
  while (m_next < m_script.actions.size() && m_script.actions[m_next].at <= now + 1e-9) {
    const ScriptAction& a = m_script.actions[m_next++];
    if (auto pace = a.table["pace"].value<double>()) {  // simulated sqrt(d/g) per video second from here on
      if (!(*pace > 0.0)) {
        throw ExploreError(fmt::format("pace must be > 0 (sqrt(d/g) per video second), at {} s", a.at));
      }
      m_simPerFrame = *pace / m_script.fps;
    }
    applyAction(ex, ex.input(), a, m_script.fps, m_width, m_height);
  }
  waitForBed(ex);
  return true;
}

// Lockstep: every frame shows the bed m_simPerFrame later (while playing), however long that takes.
void ScriptPlayer::waitForBed(Explorer& ex) {
  if (!ex.playing()) return;
  m_target += m_simPerFrame;
  m_bed.setLimit(m_target);
  const auto waitFrom = Clock::now();
  for (ex.poll(); ex.simTime() < m_target - 1e-9; ex.poll()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (seconds(waitFrom) > 600.0) throw ExploreError("the simulation stopped advancing (10 minutes for one frame)");
  }
}

void ScriptPlayer::present(const std::vector<std::uint8_t>&) {
  ++m_frame;
  m_progress.update(m_frame, m_explorer ? m_explorer->simTime() : 0.0);
}

}  // namespace booming::ui::explore

#include "app/explorer.hpp"

#include <numbers>
#include <SDL.h>
#include <fmt/format.h>
#include <imgui.h>
#include <toml++/toml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <tuple>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <thread>

#include "app/explore_input.hpp"
#include "app/explore_server.hpp"
#include "app/explore_sim.hpp"
#include "app/live_view.hpp"
#include "run/progress.hpp"
#include "run/stop_request.hpp"
#include "backends/imgui_impl_sdl.h"
#include "io/json.hpp"
#include "io/text_file.hpp"
#include "render/jpeg.hpp"
#include "render/png.hpp"
#include "render/video_encoder.hpp"
#include "sound/sonify.hpp"

namespace booming::app {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

// The running spectrum's record: 2048 rows, about 5 sqrt(d/g) at the default 40 rows per period of the chain
// model, so that the panel follows a bed that stops within seconds; its peak is searched above 0.3 times the
// chain model (beds ring at 0.47 to 0.65 of it), above a flowing bed's low-frequency noise.
constexpr std::size_t kSeriesRows = 2048;
constexpr double kLowestPeak = 0.3;
constexpr double kSpectrumEvery = 0.25;    // wall seconds between spectra
constexpr double kStateEvery = 0.25;       // wall seconds between state files
constexpr const char* kColourNames[] = {"vz", "vx", "speed", "height", "mobile", "mode"};
constexpr render::ColourMode kColourModes[] = {render::ColourMode::VerticalVelocity, render::ColourMode::DownslopeVelocity,
                                               render::ColourMode::Speed, render::ColourMode::Height,
                                               render::ColourMode::MobileFixed, render::ColourMode::ModeFilter};
constexpr const char* kPresetNames[] = {"side", "oblique", "top"};

double seconds(Clock::time_point from) { return std::chrono::duration<double>(Clock::now() - from).count(); }

// The camera: a preset's framing, orbited about the vertical, raised about the view's horizontal axis,
// zoomed and panned (in fractions of the distance to the target).
struct CameraState {
  int preset = 0;
  float orbit = 0.0f, elevation = 0.0f, zoom = 1.0f, panX = 0.0f, panY = 0.0f;
};

render::Camera cameraOf(const CameraState& c, const core::Box& box, double top, float aspect) {
  render::Camera cam = render::frameCell(static_cast<render::CameraPreset>(c.preset), static_cast<float>(box.lx),
                                         static_cast<float>(box.ly), static_cast<float>(top), aspect, c.orbit, c.zoom);
  const Eigen::Vector3f forward = (cam.target - cam.eye).normalized();
  const Eigen::Vector3f right = forward.cross(cam.up).normalized();
  const Eigen::AngleAxisf raise(c.elevation * std::numbers::pi_v<float> / 180.0f, right);
  cam.eye = cam.target + raise * (cam.eye - cam.target);
  cam.up = raise * cam.up;
  const float distance = (cam.target - cam.eye).norm();
  const Eigen::Vector3f up = right.cross((cam.target - cam.eye).normalized()).normalized();
  const Eigen::Vector3f shift = (c.panX * right + c.panY * up) * distance;
  cam.eye += shift;
  cam.target += shift;
  return cam;
}

// A slider's place and range, for scripts and tests that drive it as a person would.
struct Widget {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double min = 0, max = 0;
  bool logarithmic = false;
};

// A mouse gesture of a script, spread over frames: press at `from`, move to `to`, release.
struct Gesture {
  std::int64_t start = 0, frames = 1;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int button = 0;
};

// The explorer's interface: what the person sees and changes. Runs on the UI thread only.
class Explorer {
 public:
  Explorer(Simulation& sim, const ExploreOptions& o, int width, int height, RemoteInput& remote)
      : m_sim(sim), m_options(o), m_width(width), m_height(height), m_remote(remote), m_diameter(o.diameter) {
    const core::Box box = sim.box();
    m_radius = sim.radius();
    sim.take(m_snap);
    for (std::size_t i = 0; i < m_radius.size(); ++i) {
      m_top = std::max(m_top, static_cast<double>(m_snap.x[3 * i + 2]) + m_radius[i]);
    }
    m_theta = static_cast<float>(m_snap.theta);
    m_kn = static_cast<float>(m_snap.kn);
    m_chain = sim.chainFrequency();
    FrameComposer::Setup setup;
    setup.width = width;
    setup.height = height;
    setup.panel = true;
    setup.imgui = true;
    setup.box = box;
    setup.top = m_top;
    setup.diameter = m_diameter;
    setup.kn = m_snap.kn;
    setup.facts = factsNow();
    m_composer = std::make_unique<FrameComposer>(setup);
    mapKeysToScancodes(ImGui::GetIO());
    appendRows();
  }

  FrameComposer& composer() { return *m_composer; }
  bool quit() const { return m_quit; }
  const std::vector<std::string>& records() const { return m_records; }
  void requestQuit() { m_quit = true; }
  std::int64_t frames() const { return m_frames; }
  double simTime() const { return m_snap.time; }
  bool playing() const { return m_playing; }
  const std::string& lastScreenshot() const { return m_lastScreenshot; }

  // Where sounds go: a window plays them; a server offers them; both keep a file.
  std::function<bool(const std::vector<float>&, std::string&)> play;
  std::function<void(const std::vector<std::uint8_t>&)> offerSound;

  // --- the controls, as the widgets, keys and scripts change them ------------------------------------------
  void setPlaying(bool on) {
    m_playing = on;
    m_sim.send({on ? SimCommand::Kind::Play : SimCommand::Kind::Pause, 0.0});
  }
  void step(int samples) { m_sim.send({SimCommand::Kind::Step, static_cast<double>(samples)}); }
  void setSpeed(double speed) {
    m_speed = static_cast<float>(speed);
    m_sim.send({SimCommand::Kind::Speed, speed});
  }
  void setTheta(double theta) {
    if (!std::isfinite(theta)) throw ExploreError("theta must be a number of degrees, not " + std::to_string(theta));
    m_theta = static_cast<float>(std::clamp(theta, 0.0, 45.0));
    m_sim.send({SimCommand::Kind::Theta, m_theta});
  }
  void setKn(double kn) {
    if (!std::isfinite(kn)) throw ExploreError("kn must be a number (mg/d), not " + std::to_string(kn));
    m_kn = static_cast<float>(std::clamp(kn, 2e3, 2e7));
    m_sim.send({SimCommand::Kind::Stiffness, m_kn});
  }
  void setDiameter(double d) {
    m_diameter = std::clamp(d, 1e-6, 1e-2);
    m_composer->setDiameter(m_diameter);
  }
  void setColour(int index) {
    m_colour = std::clamp(index, 0, 5);
    m_composer->setMode(kColourModes[m_colour]);
    m_envelope.clear();
  }
  bool setColourByName(const std::string& name) {
    for (int i = 0; i < 6; ++i) {
      if (name == kColourNames[i]) {
        setColour(i);
        return true;
      }
    }
    return false;
  }
  void setPreset(int preset) {
    m_camera = CameraState{};
    m_camera.preset = std::clamp(preset, 0, 2);
  }
  void setPanel(bool shown) {
    m_panel = shown;
    m_composer->setPanel(shown);
  }
  void setControls(bool shown) { m_showControls = shown; }
  void setCaption(const std::string& text) { m_caption = text; }
  void requestScreenshot(const fs::path& path = {}) { m_screenshotTo = path.empty() ? nextName("screenshot", ".png") : path; }
  void toggleRecording() {
    try {
      if (m_encoder) stopRecording();
      else startRecording(nextName("record", ".mp4"), 30, false);
    } catch (const std::exception& e) {
      m_encoder.reset();
      note(std::string("recording failed: ") + e.what());
    }
  }
  // `lockstep`: every frame drawn is recorded (a script); else frames are taken at `fps` of wall time.
  void startRecording(const fs::path& path, int fps, bool lockstep) {
    render::VideoSettings settings;
    settings.width = m_width;
    settings.height = m_height;
    settings.fps = fps;
    m_recordFps = fps;
    m_recordEveryFrame = lockstep;
    m_nextRecordAt = 0.0;
    settings.crf = 26;  // screen content: half the bytes of crf 20, the grains still crisp
    settings.lateAudio = true;
    fs::create_directories(path.parent_path().empty() ? fs::path(".") : path.parent_path());
    m_encoder = std::make_unique<render::VideoEncoder>(path, settings);
    m_recordPath = path;
    m_recordTimes.clear();
    m_recordSeries = Series{};
    m_recordSeries.time = m_series.time;  // the rows before the first frame feed its sound
    m_recordSeries.vz = m_series.vz;
    m_recordSeries.ke = m_series.ke;
  }
  void stopRecording() {
    if (!m_encoder) return;
    std::vector<float> sound;
    const double peak = m_spectra.peakVz > 0.0 ? m_spectra.peakVz : m_chain;
    try {
      sound = sound::granularTrack(m_recordSeries.vz, m_recordSeries.time, m_recordTimes, m_recordFps,
                                   sound::PhysicalScale{m_diameter, kGravity}, 4.0 / peak, peak);
    } catch (const std::exception& e) {
      sound.assign(m_recordTimes.size() * static_cast<std::size_t>(sound::kSampleRate / m_recordFps), 0.0f);
      note(fmt::format("recorded without sound: {}", e.what()));
    }
    m_encoder->finish(&sound);
    m_records.push_back(m_recordPath.string());
    note("recorded " + m_recordPath.string() + fmt::format(" ({} frames)", m_encoder->frames()));
    m_encoder.reset();
  }
  void listen() {
    const std::size_t m = m_series.vz.size();
    if (m < 64) {
      note("listen: the record is still too short");
      return;
    }
    try {
      const sound::PhysicalScale scale{m_diameter, kGravity};
      sound::AudifyOptions options;
      options.tone = scale.hertz(m_spectra.peakVz > 0.0 ? m_spectra.peakVz : m_chain);
      const sound::AudifyResult a = sound::audify(m_series.vz, m_sim.sampleInterval(), scale, 3.0, options);
      const fs::path file = nextName("listen", ".wav");
      sound::writeAudio(file, a.samples);
      m_sounds.push_back(file.string());
      std::string why = "no window to play it in";
      const bool played = play && play(a.samples, why);
      if (offerSound) {
        std::ifstream in(file, std::ios::binary);
        offerSound(std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {}));
      }
      const double f = m_spectra.peakVz > 0.0 ? m_spectra.peakVz : m_chain;
      note(fmt::format("{} the bed's vz at d = {:.0f} um: peak {:.0f} Hz; {}", played ? "playing" : "not playing (" + why + ")",
                       m_diameter * 1e6, f * std::sqrt(kGravity / m_diameter), file.string()));
    } catch (const std::exception& e) {
      note(std::string("listen: ") + e.what());
    }
  }
  void addGesture(const Gesture& g) { m_gestures.push_back(g); }
  // Where a window's mouse button went down (its event says; ImGui's SDL backend only polls the position).
  void notePress(float x, float y) { m_pressAt = ImVec2(x, y); }
  void setLockstep(int fps) {
    m_lockstep = true;
    m_recordFps = fps;
  }
  // A slider moved as a person would: pressed where `value` lies on it (the widget's last place).
  bool slide(const std::string& name, double value, std::int64_t frame, std::int64_t frames) {
    const auto w = m_widgets.find(name);
    if (w == m_widgets.end()) return false;
    const Widget& g = w->second;
    const float pad = ImGui::GetStyle().GrabMinSize * 0.5f + 2.0f;
    double u = g.logarithmic ? std::log(value / g.min) / std::log(g.max / g.min) : (value - g.min) / (g.max - g.min);
    u = std::clamp(u, 0.0, 1.0);
    const float x = g.x0 + pad + static_cast<float>(u) * (g.x1 - g.x0 - 2.0f * pad);
    const float y = 0.5f * (g.y0 + g.y1);
    const float start = g.x0 + pad + 0.5f * (g.x1 - g.x0 - 2.0f * pad);
    addGesture({frame, std::max<std::int64_t>(1, frames), start, y, x, y, 0});
    return true;
  }

  // Takes the newest snapshot, without drawing (a script waiting for the bed to reach a frame's time).
  void poll() {
    if (m_sim.take(m_snap)) appendRows();
  }

  // --- one frame -------------------------------------------------------------------------------------------
  // `feed` hands ImGui the frame's input (a window's backend); remote input is always fed too.
  const std::vector<std::uint8_t>& frame(float deltaSeconds, const std::function<void()>& feed) {
    if (m_sim.take(m_snap)) appendRows();
    const SimStatus status = m_sim.status();
    if (!status.error.empty()) throw ExploreError("the simulation stopped: " + status.error);
    // Spectra 4 times a second (of wall time; of video time in lockstep, so that a script's video is the same
    // on any machine).
    const bool due = m_lockstep ? m_frames - m_lastSpectrumFrame >= std::max(1, m_recordFps / 4)
                                : seconds(m_lastSpectrum) > kSpectrumEvery;
    if (due || m_spectra.frequency.empty()) {
      m_spectra = runningSpectra(m_series, m_series.time.size(), m_chain, kLowestPeak);
      m_lastSpectrum = Clock::now();
      m_lastSpectrumFrame = m_frames;
      if (m_spectra.peakVz > 0.0) m_sim.send({SimCommand::Kind::ModeCentre, m_spectra.peakVz});
    }
    pushGestures();
    const render::ColourMode mode = kColourModes[m_colour];
    const std::size_t n = m_radius.size();
    m_values.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      m_values[i] = mode == render::ColourMode::ModeFilter ? m_snap.vzMode[i] : valueOf(mode, i, m_snap.x, m_snap.v);
    }
    const double range = colourRange(mode);
    const std::string label = colourLabel(mode, m_snap.modeCentre, 0.3);
    // The controls stand in a column of their own at the right, so the bed and the spectra stay visible at every size.
    m_composer->setReservedRight(m_showControls ? static_cast<int>(controlsWidth()) + 12 : 0);
    m_composer->setCamera(cameraOf(m_camera, m_sim.box(), m_top,
                                   static_cast<float>(m_composer->viewWidth()) / static_cast<float>(m_height)));
    FrameComposer::Hooks hooks;
    hooks.deltaSeconds = deltaSeconds;
    hooks.feed = [&] {
      if (feed) feed();
      m_remote.feed(ImGui::GetIO());
    };
    hooks.build = [&] { buildInterface(); };
    const std::vector<std::uint8_t>& pixels =
        m_composer->draw(m_snap.time, m_snap.x, m_values, m_radius, m_snap.fixed, range, m_spectra, label, hooks);
    ++m_frames;
    m_frameSeconds.push_back({seconds(m_started), deltaSeconds});
    while (!m_frameSeconds.empty() && m_frameSeconds.front().first < seconds(m_started) - 60.0) m_frameSeconds.pop_front();
    const double now = seconds(m_started);
    if (m_encoder && (m_recordEveryFrame || now >= m_nextRecordAt)) {
      m_encoder->addFrame(pixels.data());
      m_recordTimes.push_back(m_snap.time);
      m_nextRecordAt = std::max(m_nextRecordAt + 1.0 / m_recordFps, now - 0.5 / m_recordFps);
    }
    if (!m_screenshotTo.empty()) {
      try {
        fs::create_directories(m_screenshotTo.parent_path().empty() ? fs::path(".") : m_screenshotTo.parent_path());
        render::writePng(m_screenshotTo, pixels, m_width, m_height);
        m_lastScreenshot = m_screenshotTo.string();
        m_screenshots.push_back(m_lastScreenshot);
        note("saved " + m_lastScreenshot);
      } catch (const std::exception& e) {
        note(std::string("screenshot failed: ") + e.what());
      }
      m_screenshotTo.clear();
    }
    return pixels;
  }

  // The 5th percentile of the frame rate over the last 60 s (each frame's own rate, 1 / its duration).
  double fpsPercentile5() const {
    std::vector<double> rates;
    for (const auto& [at, dt] : m_frameSeconds) rates.push_back(dt > 0.0 ? 1.0 / dt : 0.0);
    if (rates.empty()) return 0.0;
    std::sort(rates.begin(), rates.end());
    return rates[static_cast<std::size_t>(0.05 * static_cast<double>(rates.size() - 1))];
  }
  double fpsMean() const {
    double total = 0.0;
    for (const auto& f : m_frameSeconds) total += f.second;
    return total > 0.0 ? static_cast<double>(m_frameSeconds.size()) / total : 0.0;
  }

  io::Json state() const {
    using io::fixed, io::significant;
    io::Json widgets = io::Json::object();
    for (const auto& [name, w] : m_widgets) {
      widgets[name] = {{"rect", {fixed(w.x0, 1), fixed(w.y0, 1), fixed(w.x1, 1), fixed(w.y1, 1)}},
                       {"range", {significant(w.min, 6), significant(w.max, 6)}},
                       {"log", w.logarithmic}};
    }
    io::Json j;
    j["scene"] = m_sim.scene().name;
    j["size"] = {m_width, m_height};
    j["time"] = fixed(m_snap.time, 6);
    j["theta"] = fixed(m_theta, 4);
    j["theta_applied"] = fixed(m_snap.theta, 4);
    j["kn"] = significant(m_kn, 6);
    j["kn_target"] = significant(m_snap.targetKn, 6);
    j["dt"] = significant(m_snap.dt, 6);
    j["playing"] = m_playing;
    j["speed"] = significant(m_speed, 6);
    j["simulated_per_second"] = significant(m_snap.rate, 4);
    j["diameter"] = significant(m_diameter, 6);
    j["colour"] = kColourNames[m_colour];
    j["camera"] = {{"preset", kPresetNames[m_camera.preset]},
                   {"orbit", fixed(m_camera.orbit, 3)},
                   {"elevation", fixed(m_camera.elevation, 3)},
                   {"zoom", fixed(m_camera.zoom, 4)},
                   {"pan", {fixed(m_camera.panX, 4), fixed(m_camera.panY, 4)}}};
    j["panel"] = m_panel;
    j["controls"] = m_showControls;
    j["recording"] = m_encoder != nullptr;
    j["frames"] = m_frames;
    j["fps"] = fixed(fpsMean(), 2);
    j["fps_p5_60s"] = fixed(fpsPercentile5(), 2);
    j["peak_vz"] = fixed(m_spectra.peakVz, 5);
    j["chain"] = fixed(m_chain, 5);
    j["mode_centre"] = fixed(m_snap.modeCentre, 5);
    j["input_events"] = m_remote.handled();
    j["last_key"] = m_lastKey;
    j["caption"] = m_caption;
    j["widgets"] = std::move(widgets);
    j["screenshots"] = m_screenshots;
    j["records"] = m_records;
    j["sounds"] = m_sounds;
    j["message"] = m_message;
    return j;
  }
  std::string stateJson() const { return io::jsonText(state()); }

 private:
  RunFacts factsNow() const {
    return factsOf(m_sim.scene().name, m_radius.size(), m_sim.layers(), m_chain, m_snap.theta, m_snap.kn, m_sim.scene().restitution);
  }

  void note(const std::string& text) {
    m_message = text;
    fmt::print(stderr, "explore: {}\n", text);
  }

  fs::path nextName(const std::string& stem, const std::string& extension) {
    fs::create_directories(m_options.output);
    for (int k = 1;; ++k) {
      const fs::path p = m_options.output / fmt::format("{}-{:03d}{}", stem, k, extension);
      if (!fs::exists(p)) return p;
    }
  }

  void appendRows() {
    auto add = [](Series& s, const SimSnapshot& snap, std::size_t keep) {
      s.time.insert(s.time.end(), snap.rowTime.begin(), snap.rowTime.end());
      s.vz.insert(s.vz.end(), snap.rowVz.begin(), snap.rowVz.end());
      s.ke.insert(s.ke.end(), snap.rowKe.begin(), snap.rowKe.end());
      if (keep > 0 && s.time.size() > keep + keep / 4) {
        const auto drop = static_cast<std::ptrdiff_t>(s.time.size() - keep);
        s.time.erase(s.time.begin(), s.time.begin() + drop);
        s.vz.erase(s.vz.begin(), s.vz.begin() + drop);
        s.ke.erase(s.ke.begin(), s.ke.begin() + drop);
      }
    };
    add(m_series, m_snap, kSeriesRows);
    if (m_encoder) add(m_recordSeries, m_snap, 0);
    m_snap.rowTime.clear();
    m_snap.rowVz.clear();
    m_snap.rowKe.clear();
    if (std::abs(m_snap.kn - m_factsKn) > 1e-9 * m_snap.kn || m_snap.theta != m_factsTheta) {
      m_factsKn = m_snap.kn;
      m_factsTheta = m_snap.theta;
      m_composer->setStiffness(m_snap.kn);
      m_composer->setFacts(factsNow());
    }
  }

  // The colour range: fixed, or the envelope of the last 4 mode periods of simulated time.
  double colourRange(render::ColourMode mode) {
    if (!m_autoRange) return m_range;
    if (mode == render::ColourMode::Height) return m_top;
    const double pct = percentileOf(m_values, m_snap.fixed, m_scratch,
                                    mode == render::ColourMode::ModeFilter ? kModePercentile : kPercentile);
    const double period = 1.0 / std::max(m_spectra.peakVz > 0.0 ? m_spectra.peakVz : m_chain, 1e-6);
    m_envelope.emplace_back(m_snap.time, pct);
    while (m_envelope.size() > 1 && (m_envelope.front().first < m_snap.time - 4.0 * period ||
                                     m_envelope.front().first > m_snap.time)) {
      m_envelope.pop_front();
    }
    double range = 0.0;
    for (const auto& e : m_envelope) range = std::max(range, e.second);
    return range;
  }

  // Each frame of a gesture: the press (frame 0), the moves, the last position (frame `frames`), and the
  // release a frame later, so that ImGui and the camera see the whole motion while the button is down.
  void pushGestures() {
    for (auto g = m_gestures.begin(); g != m_gestures.end();) {
      const std::int64_t k = m_frames - g->start;
      if (k < 0) {
        ++g;
        continue;
      }
      if (k > g->frames) {
        RemoteEvent up;
        up.kind = RemoteEvent::Kind::Up;
        up.button = g->button;
        m_remote.push(up);
        g = m_gestures.erase(g);
        continue;
      }
      const float u = static_cast<float>(k) / static_cast<float>(g->frames);
      RemoteEvent move;
      move.x = g->x0 + u * (g->x1 - g->x0);
      move.y = g->y0 + u * (g->y1 - g->y0);
      m_remote.push(move);
      if (k == 0) {
        RemoteEvent down;
        down.kind = RemoteEvent::Kind::Down;
        down.button = g->button;
        m_remote.push(down);
      }
      ++g;
    }
  }

  void remember(const std::string& name, double min, double max, bool logarithmic) {
    // The item's frame (a slider's rectangle includes its label, to the right of the frame).
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const float frame = min < max ? std::min(b.x - a.x, ImGui::CalcItemWidth()) : b.x - a.x;
    m_widgets[name] = Widget{a.x, a.y, a.x + frame, b.y, min, max, logarithmic};
  }

  // The mouse over the 3D view (not over a window): left drag orbits, right drag pans, the wheel zooms.
  void handleView() {
    ImGuiIO& io = ImGui::GetIO();
    const bool inView = io.MousePos.x >= static_cast<float>(m_composer->panelWidth()) && io.MousePos.x < m_width &&
                        io.MousePos.y >= 0.0f && io.MousePos.y < m_height;
    if (!io.WantCaptureMouse && inView) {
      for (int b = 0; b < 2; ++b) {
        // The press starts a drag. Its frame's motion counts from where the button went down: a window reports
        // that place (notePress); remote input presses where its pointer already is.
        if (ImGui::IsMouseClicked(b)) {
          m_drag = b;
          if (m_pressAt) {
            applyDrag(ImVec2(io.MousePos.x - m_pressAt->x, io.MousePos.y - m_pressAt->y));
            m_pressAt.reset();
          }
          return;
        }
      }
      if (io.MouseWheel != 0.0f) m_camera.zoom = std::clamp(m_camera.zoom * std::pow(1.15f, io.MouseWheel), 0.2f, 8.0f);
    }
    if (m_drag >= 0 && io.MousePos.x > -1e20f && io.MousePosPrev.x > -1e20f) applyDrag(io.MouseDelta);
    if (m_drag >= 0 && !io.MouseDown[m_drag]) m_drag = -1;  // after the motion up to the release
  }

  // Left drag orbits (0.4 degrees per pixel) and raises the camera (0.3 per pixel); right drag pans.
  void applyDrag(ImVec2 d) {
    if (m_drag == 0) {
      m_camera.orbit += 0.4f * d.x;
      m_camera.elevation = std::clamp(m_camera.elevation + 0.3f * d.y, -80.0f, 80.0f);
    } else if (m_drag == 1) {
      m_camera.panX -= d.x / static_cast<float>(m_composer->viewWidth()) / m_camera.zoom;
      m_camera.panY += d.y / static_cast<float>(m_height) / m_camera.zoom;
    }
  }

  void handleKeys() {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantTextInput) return;
    struct Key {
      int code;
      const char* name;
    };
    static const Key keys[] = {{SDL_SCANCODE_SPACE, "space"}, {SDL_SCANCODE_N, "n"},      {SDL_SCANCODE_1, "1"},
                               {SDL_SCANCODE_2, "2"},         {SDL_SCANCODE_3, "3"},      {SDL_SCANCODE_C, "c"},
                               {SDL_SCANCODE_P, "p"},         {SDL_SCANCODE_H, "h"},      {SDL_SCANCODE_R, "r"},
                               {SDL_SCANCODE_S, "s"},         {SDL_SCANCODE_L, "l"},      {SDL_SCANCODE_Q, "q"},
                               {SDL_SCANCODE_ESCAPE, "escape"}, {SDL_SCANCODE_LEFT, "left"}, {SDL_SCANCODE_RIGHT, "right"}};
    for (const Key& k : keys) {
      if (!ImGui::IsKeyPressed(k.code, false)) continue;
      m_lastKey = k.name;
      switch (k.code) {
        case SDL_SCANCODE_SPACE: setPlaying(!m_playing); break;
        case SDL_SCANCODE_N: step(1); break;
        case SDL_SCANCODE_1: setPreset(0); break;
        case SDL_SCANCODE_2: setPreset(1); break;
        case SDL_SCANCODE_3: setPreset(2); break;
        case SDL_SCANCODE_C: setColour((m_colour + 1) % 6); break;
        case SDL_SCANCODE_P: setPanel(!m_panel); break;
        case SDL_SCANCODE_H: setControls(!m_showControls); break;
        case SDL_SCANCODE_R: toggleRecording(); break;
        case SDL_SCANCODE_S: requestScreenshot(); break;
        case SDL_SCANCODE_L: listen(); break;
        case SDL_SCANCODE_LEFT: setTheta(m_theta - 0.5); break;
        case SDL_SCANCODE_RIGHT: setTheta(m_theta + 0.5); break;
        default: m_quit = true; break;
      }
    }
  }

  // The record behind the running spectrum: the bed's mean vz over its window, the cursor (red) at the time
  // of the frame shown.
  void drawRecordStrip(float width) {
    const std::size_t n = m_series.vz.size();
    if (n < 2) return;
    const std::size_t stride = std::max<std::size_t>(1, n / 240);
    m_strip.clear();
    for (std::size_t i = 0; i < n; i += stride) m_strip.push_back(static_cast<float>(m_series.vz[i]));
    const auto [lo, hi] = std::minmax_element(m_strip.begin(), m_strip.end());
    const float pad = 0.05f * std::max(*hi - *lo, 1e-6f);
    ImGui::PlotLines("##record", m_strip.data(), static_cast<int>(m_strip.size()), 0, nullptr, *lo - pad, *hi + pad,
                     ImVec2(width - 16.0f, 40.0f));
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    const double t0 = m_series.time.front(), t1 = m_series.time.back();
    const float u = t1 > t0 ? static_cast<float>(std::clamp((m_snap.time - t0) / (t1 - t0), 0.0, 1.0)) : 1.0f;
    const float x = a.x + u * (b.x - a.x);
    ImGui::GetWindowDrawList()->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), IM_COL32(230, 60, 60, 255), 2.0f);
    m_widgets["record_strip"] = Widget{a.x, a.y, b.x, b.y, t0, t1, false};
    ImGui::TextDisabled("vz_bed %.1f..%.1f (spectrum record)", t0, t1);
  }

  // The controls' column: at most 270 pixels, at most 45% of what the spectrum panel leaves.
  float controlsWidth() const {
    return std::min(270.0f, 0.45f * static_cast<float>(m_width - m_composer->panelWidth()));
  }

  void buildInterface() {
    handleView();
    handleKeys();
    const float viewLeft = static_cast<float>(m_composer->panelWidth());
    if (!m_caption.empty()) {
      ImDrawList* draw = ImGui::GetForegroundDrawList();
      const ImVec2 size = ImGui::CalcTextSize(m_caption.c_str());
      const ImVec2 at(viewLeft + 0.5f * (static_cast<float>(m_width) - viewLeft - size.x), static_cast<float>(m_height) - size.y - 14.0f);
      draw->AddRectFilled(ImVec2(at.x - 8, at.y - 5), ImVec2(at.x + size.x + 8, at.y + size.y + 5), IM_COL32(0, 0, 0, 170), 4.0f);
      draw->AddText(at, IM_COL32(255, 255, 255, 255), m_caption.c_str());
    }
    if (!m_showControls) return;
    const float width = controlsWidth();
    ImGui::SetNextWindowPos(ImVec2(static_cast<float>(m_width) - 6.0f, 6.0f), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
    ImGui::SetNextWindowSize(ImVec2(width, 0.0f), ImGuiCond_Always);
    // Never taller than the frame: a small frame scrolls the controls instead of hiding them.
    ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0.0f), ImVec2(width, static_cast<float>(m_height) - 12.0f));
    ImGui::SetNextWindowBgAlpha(0.78f);
    ImGui::Begin("booming explore", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings);
    ImGui::PushItemWidth(width * 0.55f);
    ImGui::Text("t %.2f sqrt(d/g)  %.0f fps  %.2f sqrt(d/g)/s", m_snap.time, fpsMean(), m_snap.rate);
    if (ImGui::Button(m_playing ? "pause" : "play")) setPlaying(!m_playing);
    remember("play", 0, 0, false);
    ImGui::SameLine();
    if (ImGui::Button("step")) step(1);
    remember("step", 0, 0, false);
    ImGui::SameLine();
    if (ImGui::Button(m_encoder ? "stop" : "record")) toggleRecording();
    remember("record", 0, 0, false);
    ImGui::SameLine();
    if (ImGui::Button("shot")) requestScreenshot();
    remember("screenshot", 0, 0, false);
    ImGui::SameLine();
    if (ImGui::Button("listen")) listen();
    remember("listen", 0, 0, false);
    if (ImGui::SliderFloat("speed", &m_speed, 0.0f, 5.0f, m_speed <= 0.0f ? "fastest" : "%.2f /s")) setSpeed(m_speed);
    remember("speed", 0, 5, false);
    if (ImGui::SliderFloat("theta deg", &m_theta, 0.0f, 45.0f, "%.2f")) setTheta(m_theta);
    remember("theta", 0, 45, false);
    if (ImGui::SliderFloat("kn mg/d", &m_kn, 2e3f, 2e7f, "%.3g", ImGuiSliderFlags_Logarithmic)) setKn(m_kn);
    remember("kn", 2e3, 2e7, true);
    if (std::abs(m_snap.kn - m_snap.targetKn) > 1e-6 * m_snap.targetKn) {
      ImGui::Text("  ramping: kn %.3g, dt %.2e", m_snap.kn, m_snap.dt);
    }
    float um = static_cast<float>(m_diameter * 1e6);
    if (ImGui::SliderFloat("d um", &um, 20.0f, 2000.0f, "%.0f", ImGuiSliderFlags_Logarithmic)) setDiameter(um * 1e-6);
    remember("diameter", 20, 2000, true);
    int colour = m_colour;
    if (ImGui::Combo("colour", &colour, kColourNames, 6)) setColour(colour);
    remember("colour", 0, 5, false);
    ImGui::Checkbox("auto range", &m_autoRange);
    if (!m_autoRange) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth(width * 0.3f);
      ImGui::SliderFloat("##range", &m_range, 0.001f, 2.0f, "%.3f", ImGuiSliderFlags_Logarithmic);
    }
    for (int p = 0; p < 3; ++p) {
      if (p) ImGui::SameLine();
      if (ImGui::Button(kPresetNames[p])) setPreset(p);
      remember(kPresetNames[p], 0, 0, false);
    }
    ImGui::SameLine();
    bool panel = m_panel;
    if (ImGui::Checkbox("spectrum", &panel)) setPanel(panel);
    remember("spectrum", 0, 0, false);
    const double hz = std::sqrt(kGravity / m_diameter);
    if (m_spectra.peakVz > 0.0) {
      ImGui::Text("mode %.2f = %.0f Hz, chain %.1f", m_spectra.peakVz, m_spectra.peakVz * hz, m_chain);
    } else {
      ImGui::Text("mode: collecting, chain %.1f", m_chain);
    }
    drawRecordStrip(width);
    if (!m_message.empty()) ImGui::TextWrapped("%s", m_message.c_str());
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("drag: orbit, right-drag: pan, wheel: zoom; keys: space play, n step, 1 2 3 views, c colour, "
                       "p spectrum, h controls, r record, s shot, l listen, arrows theta, q quit");
    ImGui::PopStyleColor();
    ImGui::PopItemWidth();
    ImGui::End();
  }

  Simulation& m_sim;
  const ExploreOptions& m_options;
  int m_width, m_height;
  RemoteInput& m_remote;
  double m_diameter;
  std::vector<double> m_radius;
  double m_top = 1.0;
  double m_chain = 0.0;
  double m_factsKn = 0.0, m_factsTheta = -1.0;
  SimSnapshot m_snap;
  Series m_series, m_recordSeries;
  RunningSpectra m_spectra;
  Clock::time_point m_lastSpectrum = Clock::now();
  Clock::time_point m_started = Clock::now();
  std::unique_ptr<FrameComposer> m_composer;
  std::vector<float> m_values, m_strip;
  std::vector<double> m_scratch;
  std::deque<std::pair<double, double>> m_envelope;
  std::deque<std::pair<double, double>> m_frameSeconds;  // (wall time, frame duration)
  std::map<std::string, Widget> m_widgets;
  std::vector<Gesture> m_gestures;
  CameraState m_camera;
  int m_drag = -1;
  std::optional<ImVec2> m_pressAt;
  bool m_playing = true, m_panel = true, m_showControls = true, m_autoRange = true, m_quit = false;
  float m_theta = 0.0f, m_kn = 0.0f, m_speed = 0.0f, m_range = 0.1f;
  int m_colour = 0;
  std::int64_t m_frames = 0;
  std::string m_lastKey, m_caption, m_message, m_lastScreenshot;
  fs::path m_screenshotTo, m_recordPath;
  std::unique_ptr<render::VideoEncoder> m_encoder;
  std::vector<double> m_recordTimes;
  int m_recordFps = 30;
  bool m_recordEveryFrame = false;
  double m_nextRecordAt = 0.0;
  bool m_lockstep = false;
  std::int64_t m_lastSpectrumFrame = -1000;
  std::vector<std::string> m_screenshots, m_records, m_sounds;
};

// --- the window --------------------------------------------------------------------------------------------

class Window {
 public:
  Window(int width, int height, const std::string& title) : m_width(width), m_height(height) {
    // SDL's accelerated window framebuffer would load GLX into the process beside OSMesa (seen to crash under
    // X11): the frame is copied into a plain software surface instead.
    SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
    SDL_SetHint(SDL_HINT_MOUSE_FOCUS_CLICKTHROUGH, "1");
    if (SDL_Init(SDL_INIT_VIDEO) != 0) {
      throw ExploreError(fmt::format("no display for a window (SDL: {}): on a headless machine use --serve PORT "
                                     "(a browser) or --script FILE (a video)",
                                     SDL_GetError()));
    }
    // Without a display SDL falls back to a driver that shows nothing: say so, unless it was asked for.
    const std::string driver = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
    if ((driver == "offscreen" || driver == "dummy" || driver == "evdev") && !std::getenv("SDL_VIDEODRIVER")) {
      SDL_Quit();
      throw ExploreError("no display for a window (SDL found only its '" + driver + "' video driver; is DISPLAY set?): "
                         "on a headless machine use --serve PORT (a browser) or --script FILE (a video)");
    }
    m_title = title;
  }
  // The window itself, once there is something to show (the bed may take a while to prepare).
  void open() {
    m_window = SDL_CreateWindow(m_title.c_str(), SDL_WINDOWPOS_UNDEFINED, SDL_WINDOWPOS_UNDEFINED, m_width, m_height,
                                SDL_WINDOW_SHOWN);
    if (!m_window) throw ExploreError(std::string("SDL could not open a window: ") + SDL_GetError());
  }
  ~Window() {
    if (m_audio) SDL_CloseAudioDevice(m_audio);
    if (m_window) SDL_DestroyWindow(m_window);
    SDL_Quit();
  }
  // After the ImGui context exists: its SDL backend takes the window's events. Detach before the context goes.
  void attachImGui() { m_imgui = ImGui_ImplSDL2_InitForSDLRenderer(m_window); }
  void detachImGui() {
    if (m_imgui) ImGui_ImplSDL2_Shutdown();
    m_imgui = false;
  }
  // Hands the window's events to ImGui; false when the window was closed.
  // A key pressed and released between two frames would never be seen down by ImGui (its SDL backend keeps
  // short mouse clicks, not short key taps): such a release is held back to the next frame.
  bool pump(const std::function<void(float, float)>& pressed = {}) {
    SDL_Event e;
    bool open = true;
    std::vector<SDL_Scancode> keys;
    for (const SDL_Event& d : m_deferred) ImGui_ImplSDL2_ProcessEvent(&d);
    m_deferred.clear();
    while (SDL_PollEvent(&e)) {
      if (e.type == SDL_MOUSEBUTTONDOWN && pressed) pressed(static_cast<float>(e.button.x), static_cast<float>(e.button.y));
      if (e.type == SDL_KEYDOWN) keys.push_back(e.key.keysym.scancode);
      if (e.type == SDL_KEYUP && std::find(keys.begin(), keys.end(), e.key.keysym.scancode) != keys.end()) {
        m_deferred.push_back(e);
        continue;
      }
      ImGui_ImplSDL2_ProcessEvent(&e);
      if (e.type == SDL_QUIT) open = false;
      if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_CLOSE) open = false;
    }
    return open;
  }
  void newFrame() { ImGui_ImplSDL2_NewFrame(); }
  void present(const std::vector<std::uint8_t>& rgba) {
    SDL_Surface* surface = SDL_GetWindowSurface(m_window);
    if (!surface) return;
    // A window manager may have resized the window: copy what fits.
    SDL_ConvertPixels(std::min(m_width, surface->w), std::min(m_height, surface->h), SDL_PIXELFORMAT_RGBA32, rgba.data(),
                      4 * m_width, surface->format->format, surface->pixels, surface->pitch);
    SDL_UpdateWindowSurface(m_window);
  }
  bool play(const std::vector<float>& samples, std::string& why) {
    if (!m_audio) {
      if (SDL_InitSubSystem(SDL_INIT_AUDIO) != 0) {
        why = std::string("no audio: ") + SDL_GetError();
        return false;
      }
      SDL_AudioSpec want{};
      want.freq = sound::kSampleRate;
      want.format = AUDIO_F32SYS;
      want.channels = 1;
      want.samples = 1024;
      m_audio = SDL_OpenAudioDevice(nullptr, 0, &want, nullptr, 0);
      if (!m_audio) {
        why = std::string("no audio device: ") + SDL_GetError();
        return false;
      }
    }
    SDL_ClearQueuedAudio(m_audio);
    SDL_QueueAudio(m_audio, samples.data(), static_cast<Uint32>(samples.size() * sizeof(float)));
    SDL_PauseAudioDevice(m_audio, 0);
    return true;
  }

 private:
  int m_width, m_height;
  std::string m_title;
  SDL_Window* m_window = nullptr;
  SDL_AudioDeviceID m_audio = 0;
  bool m_imgui = false;
  std::vector<SDL_Event> m_deferred;
};

// --- demo scripts ------------------------------------------------------------------------------------------

struct ScriptAction {
  double at = 0.0;  // video seconds
  toml::table table;
};

struct Script {
  std::string scene = "teaching-demo";
  std::vector<std::string> overrides;
  std::string size = "960x540";
  int fps = 30;
  double seconds = 10.0;
  double simPerSecond = 1.0;  // simulated sqrt(d/g) per video second (lockstep)
  double diameter = 200e-6;
  fs::path output;
  std::vector<ScriptAction> actions;
};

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

// Applies one action: controls through the same setters the widgets call, pointer and keys as input events.
void apply(Explorer& ex, RemoteInput& remote, const ScriptAction& a, int fps, int width, int height) {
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
void waitUntilReady(const Simulation& sim) {
  std::string last;
  for (;;) {
    const SimStatus st = sim.status();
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

int runScript(const ExploreOptions& o) {
  const Script script = loadScript(o.script);
  int width = 0, height = 0;
  parseSize(script.size, width, height);
  scene::Scene s = sceneOf(script.scene, script.overrides);
  const fs::path out = script.output.empty() ? fs::path("recordings/showcase") / (o.script.stem().string() + ".mp4") : script.output;
  if (fs::exists(out) && !o.force) throw ExploreError(out.string() + " exists: pass --force to replace it, or set demo.output");
  // Lockstep: the simulation and the drawing take turns, so the simulation may have every core.
  const int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  Simulation sim(s, o.output / "prepared" / s.name, threads);
  sim.setLimit(-std::numeric_limits<double>::infinity());  // held at the prepared state until the first frame
  waitUntilReady(sim);
  ExploreOptions options = o;
  options.diameter = script.diameter;
  RemoteInput remote;
  Explorer ex(sim, options, width, height, remote);
  const auto total = static_cast<std::int64_t>(std::llround(script.seconds * script.fps));
  double simPerFrame = script.simPerSecond / script.fps;
  ex.setLockstep(script.fps);
  ex.startRecording(out, script.fps, true);
  std::size_t next = 0;
  double target = ex.simTime();
  const auto started = Clock::now();
  run::ProgressBar progress("demo", total, run::ProgressUnit::Frames);
  for (std::int64_t k = 0; k < total; ++k) {
    if (const int signal = run::stopSignal()) {
      ex.stopRecording();
      throw run::Stopped(signal,
                         fmt::format("{}: the demo stopped after {} of its {} frames; their video is closed in {}",
                                     run::signalName(signal), k, total, out.string()),
                         "booming explore --script " + o.script.string() + " --force (a demo plays from its start)");
    }
    const double now = static_cast<double>(k) / script.fps;
    while (next < script.actions.size() && script.actions[next].at <= now + 1e-9) {
      const ScriptAction& a = script.actions[next++];
      if (auto pace = a.table["pace"].value<double>()) {  // simulated sqrt(d/g) per video second from here on
        if (!(*pace > 0.0)) throw ExploreError(fmt::format("pace must be > 0 (sqrt(d/g) per video second), at {} s", a.at));
        simPerFrame = *pace / script.fps;
      }
      apply(ex, remote, a, script.fps, width, height);
    }
    // Lockstep: every frame shows the bed simPerFrame later (while playing), however long that takes.
    if (ex.playing()) {
      target += simPerFrame;
      sim.setLimit(target);
      const auto waitFrom = Clock::now();
      for (ex.poll(); ex.simTime() < target - 1e-9; ex.poll()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        if (seconds(waitFrom) > 600.0) throw ExploreError("the simulation stopped advancing (10 minutes for one frame)");
      }
    }
    ex.frame(1.0f / static_cast<float>(script.fps), {});
    progress.update(k + 1, ex.simTime());
  }
  ex.stopRecording();
  progress.finish(ex.simTime());
  io::Json sidecar;
  sidecar["video"] = out.filename().string();
  sidecar["script"] = o.script.string();
  sidecar["command"] = "booming explore --script " + o.script.string();
  sidecar["frames"] = total;
  sidecar["fps"] = script.fps;
  sidecar["simulated_per_video_second"] = io::significant(script.simPerSecond, 6);
  sidecar["wall_seconds"] = io::fixed(seconds(started), 1);
  sidecar["state"] = ex.state();
  io::writeJsonAtomically(fs::path(out).replace_extension(".json"), sidecar);
  if (!o.stateFile.empty()) io::writeTextAtomically(o.stateFile, ex.stateJson());
  fmt::print("wrote {} ({} frames, {:g} s at {} fps, {:g} sqrt(d/g) per second) and its .json\n", out.string(), total,
             script.seconds, script.fps, script.simPerSecond);
  return 0;
}

}  // namespace

// After a stop signal in the explorer's loop: the records closed, the bed saved where a scene can start from
// it, and the command that does.
[[noreturn]] void stopExplorer(int signal, Simulation& sim, const Explorer& ex, const ExploreOptions& o,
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
      o.output == ExploreOptions{}.output ? std::string() : " -o " + o.output.string());
  throw run::Stopped(signal,
                     fmt::format("{}: the explorer stopped at t = {:.4g} sqrt(d/g) and saved the bed (theta = {:g} degrees, "
                                 "kn = {:g}) in {}{}",
                                 run::signalName(signal), ex.simTime(), sim.liveTheta(), sim.liveKn(), file.string(),
                                 records.empty() ? std::string() : "; its records are closed: " + records),
                     resume);
}

int exploreCommand(const ExploreOptions& o) {
  run::catchStopSignals();  // TERM, INT, HUP: the records are closed and the bed saved (a preparation checkpointed)
  if (!o.script.empty()) return runScript(o);
  int width = 0, height = 0;
  parseSize(o.size, width, height);
  const scene::Scene s = sceneOf(o.source, o.overrides);
  const bool window = !o.headless && (o.serve < 0 || o.window);
  if (!window && o.serve < 0) {
    throw ExploreError("--headless needs --serve PORT (a browser view) or --script FILE (a video): nothing would show");
  }
  std::unique_ptr<Window> win;
  if (window) win = std::make_unique<Window>(width, height, "booming explore: " + s.name);
  RemoteInput remote;
  std::unique_ptr<FrameServer> server;
  if (o.serve >= 0) {
    server = std::make_unique<FrameServer>(o.bind, o.serve, width, height, remote);
    fmt::print("explore: serving http://{}:{}/ (the frames, and input back from the page)\n", o.bind, server->port());
    std::fflush(stdout);
  }
  const int threads = o.threads > 0 ? o.threads : defaultThreads();
  Simulation sim(s, o.output / "prepared" / s.name, threads);
  waitUntilReady(sim);
  Explorer ex(sim, o, width, height, remote);
  if (win) win->open();
  struct Detach {  // the SDL backend leaves before the explorer's ImGui context does
    Window* w;
    ~Detach() {
      if (w) w->detachImGui();
    }
  } detach{win.get()};
  if (win) {
    win->attachImGui();
    ex.play = [&](const std::vector<float>& samples, std::string& why) { return win->play(samples, why); };
  }
  std::unique_ptr<render::JpegEncoder> jpeg;
  if (server) {
    jpeg = std::make_unique<render::JpegEncoder>(width, height);
    ex.offerSound = [&](const std::vector<std::uint8_t>& wav) { server->publishSound(wav); };
  }
  const auto started = Clock::now();
  auto last = Clock::now(), lastState = Clock::now() - std::chrono::seconds(1);
  std::vector<std::uint8_t> encoded;
  constexpr double kMinFrame = 1.0 / 60.0;  // at most 60 frames/s: the rest of the core is the simulation's
  while (!ex.quit() && run::stopSignal() == 0) {
    if (win && !win->pump([&](float x, float y) { ex.notePress(x, y); })) break;
    const double dt = std::max(1e-4, seconds(last));
    last = Clock::now();
    std::function<void()> feed;
    if (win) feed = [&] { win->newFrame(); };
    const std::vector<std::uint8_t>& pixels = ex.frame(static_cast<float>(dt), feed);
    if (win) win->present(pixels);
    if (server && server->watched()) {
      jpeg->encode(pixels.data(), encoded);
      server->publishFrame(std::move(encoded));
      encoded = {};
    }
    if (seconds(lastState) > kStateEvery) {
      lastState = Clock::now();
      const std::string state = ex.stateJson();
      if (server) server->publishState(state);
      if (!o.stateFile.empty()) io::writeTextAtomically(o.stateFile, state);
    }
    if (o.quitAfter > 0.0 && seconds(started) > o.quitAfter) break;
    const double spent = seconds(last);
    if (spent < kMinFrame) std::this_thread::sleep_for(std::chrono::duration<double>(kMinFrame - spent));
  }
  ex.stopRecording();
  const std::string state = ex.stateJson();
  if (!o.stateFile.empty()) io::writeTextAtomically(o.stateFile, state);
  if (const int signal = run::stopSignal()) stopExplorer(signal, sim, ex, o, s);
  fmt::print("explore: {} frames in {:.1f} s, {:.1f} frames/s on average, 5th percentile {:.1f} over the last 60 s\n",
             ex.frames(), seconds(started), ex.fpsMean(), ex.fpsPercentile5());
  return 0;
}

}  // namespace booming::app

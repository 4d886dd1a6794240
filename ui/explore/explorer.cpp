#include "ui/explore/explorer.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

#include "io/json.hpp"
#include "render/png.hpp"
#include "sound/sonify.hpp"

namespace booming::ui::explore {

namespace {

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

}  // namespace

Explorer::Explorer(run::LiveBed& bed, const Options& o, int width, int height, RemoteInput& remote)
    : m_bed(bed), m_options(o), m_width(width), m_height(height), m_remote(remote), m_diameter(o.diameter) {
  const core::Box box = bed.box();
  m_radius = bed.radius();
  bed.take(m_snap);
  for (std::size_t i = 0; i < m_radius.size(); ++i) {
    m_top = std::max(m_top, static_cast<double>(m_snap.x[3 * i + 2]) + m_radius[i]);
  }
  m_theta = static_cast<float>(m_snap.theta);
  m_kn = static_cast<float>(m_snap.kn);
  m_chain = bed.chainFrequency();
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

// --- the controls, as the widgets, keys and scripts change them ------------------------------------------
void Explorer::setPlaying(bool on) {
  m_playing = on;
  m_bed.send({on ? run::LiveCommand::Kind::Play : run::LiveCommand::Kind::Pause, 0.0});
}

void Explorer::setSpeed(double speed) {
  m_speed = static_cast<float>(speed);
  m_bed.send({run::LiveCommand::Kind::Speed, speed});
}

void Explorer::setTheta(double theta) {
  if (!std::isfinite(theta)) throw ExploreError("theta must be a number of degrees, not " + std::to_string(theta));
  m_theta = static_cast<float>(std::clamp(theta, 0.0, 45.0));
  m_bed.send({run::LiveCommand::Kind::Theta, m_theta});
}

void Explorer::setKn(double kn) {
  if (!std::isfinite(kn)) throw ExploreError("kn must be a number (mg/d), not " + std::to_string(kn));
  m_kn = static_cast<float>(std::clamp(kn, 2e3, 2e7));
  m_bed.send({run::LiveCommand::Kind::Stiffness, m_kn});
}

void Explorer::setDiameter(double d) {
  m_diameter = std::clamp(d, 1e-6, 1e-2);
  m_composer->setDiameter(m_diameter);
}

void Explorer::setColour(int index) {
  m_colour = std::clamp(index, 0, 5);
  m_composer->setMode(kColourModes[m_colour]);
  m_envelope.clear();
}

bool Explorer::setColourByName(const std::string& name) {
  for (int i = 0; i < 6; ++i) {
    if (name == kColourNames[i]) {
      setColour(i);
      return true;
    }
  }
  return false;
}

void Explorer::setPreset(int preset) {
  m_camera = CameraState{};
  m_camera.preset = std::clamp(preset, 0, 2);
}

void Explorer::setPanel(bool shown) {
  m_panel = shown;
  m_composer->setPanel(shown);
}

void Explorer::toggleRecording() {
  try {
    if (m_encoder) stopRecording();
    else startRecording(nextName("record", ".mp4"), 30, false);
  } catch (const std::exception& e) {
    m_encoder.reset();
    note(std::string("recording failed: ") + e.what());
  }
}

// `lockstep`: every frame drawn is recorded (a script); else frames are taken at `fps` of wall time.
void Explorer::startRecording(const fs::path& path, int fps, bool lockstep) {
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

void Explorer::stopRecording() {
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

void Explorer::listen() {
  const std::size_t m = m_series.vz.size();
  if (m < 64) {
    note("listen: the record is still too short");
    return;
  }
  try {
    const sound::PhysicalScale scale{m_diameter, kGravity};
    sound::AudifyOptions options;
    options.tone = scale.hertz(m_spectra.peakVz > 0.0 ? m_spectra.peakVz : m_chain);
    const sound::AudifyResult a = sound::audify(m_series.vz, m_bed.sampleInterval(), scale, 3.0, options);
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

void Explorer::setLockstep(int fps) {
  m_lockstep = true;
  m_recordFps = fps;
}

// A slider moved as a person would: pressed where `value` lies on it (the widget's last place).
bool Explorer::slide(const std::string& name, double value, std::int64_t frame, std::int64_t frames) {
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
void Explorer::poll() {
  if (m_bed.take(m_snap)) appendRows();
}

// --- one frame -------------------------------------------------------------------------------------------
// `feed` hands ImGui the frame's input (a window's backend); remote input is always fed too.
const std::vector<std::uint8_t>& Explorer::frame(float deltaSeconds, const std::function<void()>& feed) {
  if (m_bed.take(m_snap)) appendRows();
  const run::LiveStatus status = m_bed.status();
  if (!status.error.empty()) throw ExploreError("the simulation stopped: " + status.error);
  // Spectra 4 times a second (of wall time; of video time in lockstep, so that a script's video is the same
  // on any machine).
  const bool due = m_lockstep ? m_frames - m_lastSpectrumFrame >= std::max(1, m_recordFps / 4)
                              : seconds(m_lastSpectrum) > kSpectrumEvery;
  if (due || m_spectra.frequency.empty()) {
    m_spectra = runningSpectra(m_series, m_series.time.size(), m_chain, kLowestPeak);
    m_lastSpectrum = Clock::now();
    m_lastSpectrumFrame = m_frames;
    if (m_spectra.peakVz > 0.0) m_bed.send({run::LiveCommand::Kind::ModeCentre, m_spectra.peakVz});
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
  m_composer->setCamera(cameraOf(m_camera, m_bed.box(), m_top,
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
double Explorer::fpsPercentile5() const {
  std::vector<double> rates;
  for (const auto& [at, dt] : m_frameSeconds) rates.push_back(dt > 0.0 ? 1.0 / dt : 0.0);
  if (rates.empty()) return 0.0;
  std::sort(rates.begin(), rates.end());
  return rates[static_cast<std::size_t>(0.05 * static_cast<double>(rates.size() - 1))];
}

double Explorer::fpsMean() const {
  double total = 0.0;
  for (const auto& f : m_frameSeconds) total += f.second;
  return total > 0.0 ? static_cast<double>(m_frameSeconds.size()) / total : 0.0;
}

io::Json Explorer::state() const {
  using io::fixed, io::significant;
  io::Json widgets = io::Json::object();
  for (const auto& [name, w] : m_widgets) {
    widgets[name] = {{"rect", {fixed(w.x0, 1), fixed(w.y0, 1), fixed(w.x1, 1), fixed(w.y1, 1)}},
                     {"range", {significant(w.min, 6), significant(w.max, 6)}},
                     {"log", w.logarithmic}};
  }
  io::Json j;
  j["scene"] = m_bed.scene().name;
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

std::string Explorer::stateJson() const { return io::jsonText(state()); }

RunFacts Explorer::factsNow() const {
  return factsOf(m_bed.scene().name, m_radius.size(), m_bed.layers(), m_chain, m_snap.theta, m_snap.kn, m_bed.scene().restitution);
}

void Explorer::note(const std::string& text) {
  m_message = text;
  fmt::print(stderr, "explore: {}\n", text);
}

fs::path Explorer::nextName(const std::string& stem, const std::string& extension) {
  fs::create_directories(m_options.output);
  for (int k = 1;; ++k) {
    const fs::path p = m_options.output / fmt::format("{}-{:03d}{}", stem, k, extension);
    if (!fs::exists(p)) return p;
  }
}

void Explorer::appendRows() {
  auto add = [](Series& s, const run::LiveSnapshot& snap, std::size_t keep) {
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
double Explorer::colourRange(render::ColourMode mode) {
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
void Explorer::pushGestures() {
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

}  // namespace booming::ui::explore

#pragma once
// The explorer's state and controls, as plain code: what the person sees (the bed, the spectrum panel, the
// controls' window) and changes (play, step, speed, theta, kn, d, colour, camera, panel, records, shots,
// sounds). It steers a bed through run::LiveBed (the engine's own thread, run/live_run.hpp), draws every frame
// offscreen with a ui::FrameComposer (the very pixels a video records), and takes its input as Dear ImGui
// does; where the input comes from and where the frames go is a backend's business (ui/explore/backend.hpp).
// Runs on the UI thread only.
#include <imgui.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/json.hpp"

#include "render/video_encoder.hpp"
#include "run/live_run.hpp"
#include "ui/explore/explore.hpp"
#include "ui/explore/remote_input.hpp"
#include "ui/live_view.hpp"

namespace booming::ui::explore {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline double seconds(Clock::time_point from) { return std::chrono::duration<double>(Clock::now() - from).count(); }

// The running spectrum's record: 2048 rows, about 5 sqrt(d/g) at the default 40 rows per period of the chain
// model, so that the panel follows a bed that stops within seconds; its peak is searched above 0.3 times the
// chain model (beds ring at 0.47 to 0.65 of it), above a flowing bed's low-frequency noise.
inline constexpr std::size_t kSeriesRows = 2048;
inline constexpr double kLowestPeak = 0.3;
inline constexpr double kSpectrumEvery = 0.25;  // wall seconds between spectra
inline constexpr const char* kColourNames[] = {"vz", "vx", "speed", "height", "mobile", "mode"};
inline constexpr render::ColourMode kColourModes[] = {
    render::ColourMode::VerticalVelocity, render::ColourMode::DownslopeVelocity, render::ColourMode::Speed,
    render::ColourMode::Height, render::ColourMode::MobileFixed, render::ColourMode::ModeFilter};
inline constexpr const char* kPresetNames[] = {"side", "oblique", "top"};


// The camera: a preset's framing, orbited about the vertical, raised about the view's horizontal axis,
// zoomed and panned (in fractions of the distance to the target).
struct CameraState {
  int preset = 0;
  float orbit = 0.0f, elevation = 0.0f, zoom = 1.0f, panX = 0.0f, panY = 0.0f;
};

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

class Explorer {
 public:
  Explorer(run::LiveBed& bed, const Options& o, int width, int height, RemoteInput& remote);

  FrameComposer& composer() { return *m_composer; }
  bool quit() const { return m_quit; }
  const std::vector<std::string>& records() const { return m_records; }
  std::int64_t frames() const { return m_frames; }
  double simTime() const { return m_snap.time; }
  bool playing() const { return m_playing; }
  RemoteInput& input() { return m_remote; }

  // Where sounds go besides their file (the frame loop sets them from its backends): a window plays them, a
  // server offers them.
  std::function<bool(const std::vector<float>&, std::string&)> play;
  std::function<void(const std::vector<std::uint8_t>&)> offerSound;

  // --- the controls, as the widgets, keys and scripts change them ------------------------------------------
  void setPlaying(bool on);
  void step(int samples) { m_bed.send({run::LiveCommand::Kind::Step, static_cast<double>(samples)}); }
  void setSpeed(double speed);
  void setTheta(double theta);
  void setKn(double kn);
  void setDiameter(double d);
  void setColour(int index);
  bool setColourByName(const std::string& name);
  void setPreset(int preset);
  void setPanel(bool shown);
  void setControls(bool shown) { m_showControls = shown; }
  void setCaption(const std::string& text) { m_caption = text; }
  void requestScreenshot(const fs::path& path = {}) { m_screenshotTo = path.empty() ? nextName("screenshot", ".png") : path; }
  void toggleRecording();
  // `lockstep`: every frame drawn is recorded (a script); else frames are taken at `fps` of wall time.
  void startRecording(const fs::path& path, int fps, bool lockstep);
  void stopRecording();
  void listen();
  void addGesture(const Gesture& g) { m_gestures.push_back(g); }
  // Where a window's mouse button went down (its event says; ImGui's SDL backend only polls the position).
  void notePress(float x, float y) { m_pressAt = ImVec2(x, y); }
  void setLockstep(int fps);
  // A slider moved as a person would: pressed where `value` lies on it (the widget's last place).
  bool slide(const std::string& name, double value, std::int64_t frame, std::int64_t frames);

  // Takes the newest snapshot, without drawing (a script waiting for the bed to reach a frame's time).
  void poll();

  // --- one frame -------------------------------------------------------------------------------------------
  // `feed` hands ImGui the frame's input (a window's backend); remote input is always fed too.
  const std::vector<std::uint8_t>& frame(float deltaSeconds, const std::function<void()>& feed);

  // The 5th percentile of the frame rate over the last 60 s (each frame's own rate, 1 / its duration).
  double fpsPercentile5() const;
  double fpsMean() const;

  io::Json state() const;            // members, order and precision as documented in docs/explorer.md
  std::string stateJson() const;

 private:
  RunFacts factsNow() const;

  void note(const std::string& text);

  fs::path nextName(const std::string& stem, const std::string& extension);

  void appendRows();

  // The colour range: fixed, or the envelope of the last 4 mode periods of simulated time.
  double colourRange(render::ColourMode mode);

  // Each frame of a gesture: the press (frame 0), the moves, the last position (frame `frames`), and the
  // release a frame later, so that ImGui and the camera see the whole motion while the button is down.
  void pushGestures();

  void remember(const std::string& name, double min, double max, bool logarithmic);

  // The mouse over the 3D view (not over a window): left drag orbits, right drag pans, the wheel zooms.
  void handleView();

  // Left drag orbits (0.4 degrees per pixel) and raises the camera (0.3 per pixel); right drag pans.
  void applyDrag(ImVec2 d);

  void handleKeys();

  // The record behind the running spectrum: the bed's mean vz over its window, the cursor (red) at the time
  // of the frame shown.
  void drawRecordStrip(float width);

  // The controls' column: at most 270 pixels, at most 45% of what the spectrum panel leaves.
  float controlsWidth() const;

  void buildInterface();

  run::LiveBed& m_bed;
  const Options& m_options;
  int m_width, m_height;
  RemoteInput& m_remote;
  double m_diameter;
  std::vector<double> m_radius;
  double m_top = 1.0;
  double m_chain = 0.0;
  double m_factsKn = 0.0, m_factsTheta = -1.0;
  run::LiveSnapshot m_snap;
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

}  // namespace booming::ui::explore

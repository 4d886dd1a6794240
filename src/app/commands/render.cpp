// booming render: an MP4 video of the bed (OSMesa + libav), either of a finished run's trajectory.h5 or of a
// scene simulated for the purpose, in a pipeline: the engine runs on the main thread while a render thread
// draws each frame as it comes and the encoder's thread compresses it, so a video costs little more than
// its simulation. The frames' sources are ui's: a folder's trajectory and its colouring (ui/video_source.hpp),
// or a run as it goes through the render thread's queue (ui/video_pipeline.hpp); here the options, the
// drawing loops and the sidecar.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "analysis/spectrum.hpp"
#include "app/commands/commands.hpp"
#include "ui/live_view.hpp"
#include "ui/video_pipeline.hpp"
#include "ui/video_source.hpp"
#include "run/progress.hpp"
#include "core/protocol.hpp"
#include "io/h5md.hpp"
#include "io/json.hpp"
#include "io/text_file.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/gl_context.hpp"
#include "render/sphere_renderer.hpp"
#include "render/video_encoder.hpp"
#include "run/runner.hpp"
#include "run/stop_request.hpp"
#include "scene/scene.hpp"
#include "sound/sonify.hpp"
#include "ui/imgui_gl.hpp"
#include "ui/spectrum_panel.hpp"

namespace booming::app::commands {

using namespace ui;  // the rules a video frame shares with the explorer (ui/live_view.hpp)

namespace fs = std::filesystem;

namespace {

struct RenderOptions {
  std::string source;                // a run folder with trajectory.h5, or a scene (name or TOML file)
  std::vector<std::string> overrides;  // --set for a scene
  std::filesystem::path runDir;      // where a scene's run goes (default recordings/<scene.name>/)
  std::filesystem::path output;      // default <run folder>/video.mp4
  std::string camera = "side";
  std::string colour = "vz";
  std::string size = "1280x720";
  int fps = 30;
  std::optional<double> range;       // colour range (sqrt(gd) or d); default an envelope of the 80th percentile
  double modeBand = 0.3;             // mode filter: bandwidth relative to the mode frequency
  float orbit = 0.0f;                // degrees
  float zoom = 1.0f;
  bool force = false;
  bool panel = true;                 // the spectrum panel beside the bed (needs series.h5)
  double diameter = 200e-6;          // m, for the Hz and N/m of the panel and the soundtrack's pitch
  bool audio = false;                // a soundtrack: the bed's vz at the physical scale, in sync (AAC)
  int threads = 0;                   // engine threads for a scene (0: the scene's)
};

// The composer's setup from the command's options and what the source knows.
FrameComposer::Setup composerSetup(const RenderOptions& o, int width, int height, bool panel, const core::Box& box,
                                   double top, double kn, const RunFacts& facts) {
  FrameComposer::Setup setup;
  setup.width = width;
  setup.height = height;
  setup.preset = render::parseCameraPreset(o.camera);
  setup.mode = render::parseColourMode(o.colour);
  setup.orbit = o.orbit;
  setup.zoom = o.zoom;
  setup.panel = panel;
  setup.box = box;
  setup.top = top;
  setup.diameter = o.diameter;
  setup.kn = kn;
  setup.facts = facts;
  return setup;
}

struct VideoFacts {
  fs::path out;
  std::int64_t frames = 0;
  double t0 = 0.0, t1 = 0.0, frameDt = 0.0;
  double modeFrequency = 0.0;
  double rangeMin = 0.0, rangeMax = 0.0;
  std::string rangeRule, renderer, audio, source;
  int panelWidth = 0;
  // Which window mode_frequency belongs to, and the mode as tracked through the video (as the panel tracks it).
  std::string modeWindow, trackRule;
  std::vector<double> trackTimes, trackFrequencies;
};

// At most ~120 evenly spread entries of a track, as a JSON array.
io::Json jsonArray(const std::vector<double>& v, std::size_t stride) {
  io::Json out = io::Json::array();
  for (std::size_t k = 0; k < v.size(); k += stride) out.push_back(io::significant(v[k], 5));
  return out;
}

void writeSidecar(const RenderOptions& o, int width, int height, const VideoFacts& v) {
  const double framesPerPeriod = v.modeFrequency > 0.0 && v.frameDt > 0.0 ? 1.0 / (v.modeFrequency * v.frameDt) : 0.0;
  const render::ColourMode mode = render::parseColourMode(o.colour);
  const fs::path sidecar = fs::path(v.out).replace_extension(".json");
  const std::size_t stride = std::max<std::size_t>(1, (v.trackTimes.size() + 119) / 120);
  io::Json j;
  j["video"] = v.out.filename().string();
  j["source"] = v.source;
  j["frames"] = v.frames;
  j["fps"] = o.fps;
  j["size"] = {width, height};
  j["view_columns"] = {v.panelWidth, width};
  j["simulated_time"] = {io::number(v.t0), io::number(v.t1)};
  j["simulated_time_per_frame"] = io::significant(v.frameDt, 6);
  j["simulated_time_per_video_second"] = io::significant(v.frameDt * o.fps, 6);
  j["mode_frequency"] = io::number(v.modeFrequency);
  j["mode_frequency_window"] = v.modeWindow;
  j["tracked_mode"] = {{"rule", v.trackRule},
                       {"time", jsonArray(v.trackTimes, stride)},
                       {"frequency", jsonArray(v.trackFrequencies, stride)}};
  j["frames_per_mode_period"] = io::fixed(framesPerPeriod, 3);
  j["camera"] = o.camera;
  j["colour"] = o.colour;
  j["colour_range"] = {io::significant(v.rangeMin, 6), io::significant(v.rangeMax, 6)};
  j["colour_scale"] = v.rangeRule;
  j["colour_map"] = render::isSigned(mode) ? "diverging: blue -range, white 0, red +range; fixed grains gray"
                                           : "sequential: dark blue 0 to yellow range; fixed grains gray";
  j["renderer"] = v.renderer;
  j["audio"] = v.audio;
  j["units"] = "time sqrt(d/g), velocity sqrt(g d), frequency sqrt(g/d)";
  io::writeJsonAtomically(sidecar, j);
  fmt::print("wrote {} ({} frames at {} fps, {:.4g} sqrt(d/g) per video second) and {}\n", v.out.string(), v.frames,
             o.fps, v.frameDt * o.fps, sidecar.filename().string());
}

void warnIfAliased(double modeFrequency, double frameDt) {
  if (modeFrequency > 0.0 && frameDt > 0.0 && 1.0 / (modeFrequency * frameDt) < 8.0) {
    fmt::print(stderr, "warning: {:.1f} frames per period of the mode at f = {:.3f} sqrt(g/d): the video under-"
                       "resolves it (8 or more wanted); lower output.frame_interval\n",
               1.0 / (modeFrequency * frameDt), modeFrequency);
  }
}

std::string audioNote(const RenderOptions& o, double grainUnits) {
  return o.audio ? fmt::format("AAC mono 48 kHz: vz_bed at the physical scale of d = {:g} m (1 sqrt(g/d) = {:.1f} Hz), "
                               "Hann grains of {:.3g} sqrt(d/g) around the frame shown, overlap-added with "
                               "waveform-similarity alignment (WSOLA)",
                               o.diameter, std::sqrt(kGravity / o.diameter), grainUnits)
                 : std::string("none");
}

void parseSize(const RenderOptions& o, int& width, int& height) {
  try {
    std::tie(width, height) = parseFrameSize(o.size);
  } catch (const std::invalid_argument& e) {
    throw render::RenderError(e.what());
  }
}

// --- a finished run ----------------------------------------------------------------------------------------

// The window the analysis took mode_frequency from, and the mode tracked over +-4 periods around each frame.
void describeMode(const fs::path& dir, const Series& series, double f, const std::vector<double>& times, VideoFacts& v) {
  const auto from = io::readJsonNumber(dir / "analysis.json", "from");
  const auto samples = io::readJsonNumber(dir / "analysis.json", "samples");
  const auto interval = io::readJsonNumber(dir / "analysis.json", "sample_interval");
  v.modeWindow = from && samples && interval
                     ? fmt::format("analysis.json: the peak of vz_bed over t = {:.4g} .. {:.4g}", *from, *from + *samples * *interval)
                     : "no analysis.json: the peak of the running spectrum of the whole series (or the chain model)";
  if (f > 0.0 && series.time.size() >= 64) {
    v.trackTimes = times;
    v.trackFrequencies = analysis::peakTrack(series.vz, series.time, times, 4.0 / f, 4.0 / f, f / 1.6, 1.6 * f, f);
    v.trackRule = fmt::format("the peak of vz_bed over +-4 periods around each frame, within a factor 1.6 of {:.4g}", f);
  }
}

int renderFolder(const RenderOptions& o, const fs::path& dir) {
  int width = 0, height = 0;
  parseSize(o, width, height);
  render::parseCameraPreset(o.camera);  // a bad --camera fails before any work
  const render::ColourMode mode = render::parseColourMode(o.colour);
  const io::TrajectoryReader trajectory(dir / "trajectory.h5");
  if (trajectory.frames() == 0) throw render::RenderError((dir / "trajectory.h5").string() + " holds no frames");
  const fs::path out = o.output.empty() ? dir / "video.mp4" : o.output;
  if (fs::exists(out) && !o.force) {
    throw render::RenderError(out.string() + " exists: choose another -o or pass --force to replace it");
  }
  const auto& times = trajectory.times();
  const std::size_t frames = trajectory.frames();
  const double frameDt = frames > 1 ? (times.back() - times.front()) / static_cast<double>(frames - 1) : 0.0;
  const FolderFacts folder = readFolderFacts(dir);
  const std::optional<double>& modeFrequency = folder.modeFrequency;
  const bool panel = o.panel && folder.haveSeries && fs::exists(dir / "state.h5");
  warnIfAliased(modeFrequency.value_or(0.0), frameDt);
  if (mode == render::ColourMode::ModeFilter && !(modeFrequency && *modeFrequency > 0.0)) {
    throw render::RenderError(dir.string() + " has no mode frequency for the mode filter (no analysis.json, "
                                             "series.h5 or summary.json): run booming analyse first");
  }
  FolderColouring colouring(trajectory, {render::parseColourMode(o.colour), o.range, o.modeBand}, folder, frameDt);
  FrameComposer composer(composerSetup(o, width, height, panel, trajectory.box(), colouring.top(), folder.kn, folder.facts));

  render::VideoSettings settings;
  settings.width = width;
  settings.height = height;
  settings.fps = o.fps;
  std::vector<float> soundtrack;
  double grainUnits = 0.0;
  if (o.audio) {
    if (!folder.haveSeries) throw render::RenderError((dir / "series.h5").string() + " is missing: --audio plays the run's series");
    // Grains of 4 periods of the mode (or 1 sqrt(d/g) when no frequency is known).
    grainUnits = modeFrequency && *modeFrequency > 0.0 ? 4.0 / *modeFrequency : 1.0;
    soundtrack = sound::granularTrack(folder.series.vz, folder.series.time, times, o.fps,
                                      sound::PhysicalScale{o.diameter, kGravity}, grainUnits, modeFrequency.value_or(0.0));
    settings.audio = &soundtrack;
  }
  render::VideoEncoder encoder(out, settings);
  std::string label = colourLabel(mode, modeFrequency.value_or(0.0), o.modeBand);
  VideoFacts video;
  video.rangeMin = 1e300;
  run::ProgressBar progress("render", static_cast<std::int64_t>(frames), run::ProgressUnit::Frames);
  std::size_t m = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    colouring.load(k);
    const double range = colouring.range(k);
    video.rangeMin = std::min(video.rangeMin, range);
    video.rangeMax = std::max(video.rangeMax, range);
    while (m < folder.series.time.size() && folder.series.time[m] <= times[k] + 1e-9) ++m;
    const RunningSpectra spectra = panel ? runningSpectra(folder.series, m, folder.facts.chain) : RunningSpectra{};
    if (!colouring.centres().empty()) label = colourLabel(mode, colouring.centres()[k], o.modeBand);
    encoder.addFrame(composer.draw(times[k], colouring.positions(), colouring.values(), trajectory.radius(),
                                   colouring.fixed(), range, spectra, label).data());
    progress.update(static_cast<std::int64_t>(k + 1), times[k]);
  }
  encoder.finish();
  progress.finish(times.back());

  video.out = out;
  video.source = dir.string();
  video.frames = static_cast<std::int64_t>(frames);
  video.t0 = times.front();
  video.t1 = times.back();
  video.frameDt = frameDt;
  video.modeFrequency = modeFrequency.value_or(0.0);
  describeMode(dir, folder.series, video.modeFrequency, times, video);
  video.rangeRule = colouring.rangeRule();
  video.renderer = composer.description();
  video.audio = audioNote(o, grainUnits);
  video.panelWidth = composer.panelWidth();
  writeSidecar(o, width, height, video);
  return 0;
}

// --- a scene, simulated and rendered at once ---------------------------------------------------------------

// The scene to simulate and render, checked before anything is written: one run (not a sweep) that writes
// frames, into a folder (and a video) that hold no result unless --force.
struct SceneVideo {
  scene::Scene scene;
  fs::path dir, out;
};

SceneVideo sceneVideo(const RenderOptions& o) {
  SceneVideo v;
  scene::Scene& s = v.scene;
  s = scene::loadScene(scene::resolveScenePath(o.source));
  for (const auto& a : o.overrides) scene::applyOverride(s, a);
  scene::validate(s, "the scene after --set");
  if (o.threads > 0) s.threads = o.threads;
  if (scene::expandSweep(s).size() > 1) {
    throw render::RenderError("the scene '" + s.name + "' is a sweep: run it with booming run, then render each "
                              "point's folder");
  }
  v.dir = o.runDir.empty() ? fs::path("recordings") / s.name : o.runDir;
  v.out = o.output.empty() ? v.dir / "video.mp4" : o.output;
  std::vector<fs::path> existing;
  for (const auto& f : run::outputFiles()) {
    if (fs::exists(v.dir / f)) existing.push_back(v.dir / f);
  }
  if (fs::exists(v.out)) existing.push_back(v.out);
  if (!existing.empty() && !o.force) {
    throw render::RenderError(existing.front().string() + " exists: choose another folder with --run-dir (and -o), "
                              "render the finished run with booming render " + v.dir.string() + ", or pass --force");
  }
  if (!(s.frameInterval > 0.0)) {
    throw render::RenderError("the scene '" + s.name + "' writes no frames: set output.frame_interval (e.g. --set "
                              "output.frame_interval=0.025, 8 or more frames per period of the mode)");
  }
  return v;
}

// What the sidecar says of a video drawn beside its simulation.
void describeLiveVideo(const RenderOptions& o, const SceneVideo& v, const std::vector<double>& frameTimes, double peak,
                       VideoFacts& facts) {
  const render::ColourMode mode = render::parseColourMode(o.colour);
  facts.out = v.out;
  facts.source = "scene " + v.scene.name + " (simulated and rendered in one pipeline)";
  facts.frames = static_cast<std::int64_t>(frameTimes.size());
  facts.t0 = frameTimes.front();
  facts.t1 = frameTimes.back();
  facts.frameDt = frameTimes.size() > 1 ? (facts.t1 - facts.t0) / static_cast<double>(frameTimes.size() - 1) : 0.0;
  facts.modeFrequency = peak;
  facts.modeWindow = "the panel's running spectrum of vz_bed over the whole record, at its last frame";
  facts.trackTimes = frameTimes;
  facts.trackRule = "the panel's running spectrum's peak at each frame (the series so far)";
  facts.rangeRule = o.range ? "fixed (--range)"
                            : fmt::format("live envelope: {:.0f}th percentile of |value| per frame, maximised over the "
                                          "last 4 mode periods",
                                          mode == render::ColourMode::ModeFilter ? 100 * kModePercentile : 100 * kPercentile);
  if (mode == render::ColourMode::ModeFilter) {
    facts.rangeRule += fmt::format("; values: vz band-passed (2nd order, causal) at the peak of the last 8 periods, "
                                   "bandwidth {:.2g} of it", o.modeBand);
  }
}

// The render thread's work: its own OSMesa context, composer and encoder; the first frame fixes the framing.
// Draws every frame the queue hands it until the last, then finishes the video and fills `facts`; adds the
// seconds it was busy to `busy`.
void drawLive(FrameQueue& queue, const RenderOptions& o, const SceneVideo& v, int width, int height, VideoFacts& facts,
              double& busy) {
  const scene::Scene& s = v.scene;
  const render::ColourMode mode = render::parseColourMode(o.colour);
  LiveFrame first = queue.pop();
  if (first.last) return;
  const RunFacts runFacts = first.facts;
  const std::vector<double> radius = first.radius;
  const std::size_t n = radius.size();
  double top = 1.0;
  for (std::size_t i = 0; i < n; ++i) top = std::max(top, static_cast<double>(first.x[3 * i + 2]) + radius[i]);
  FrameComposer composer(composerSetup(o, width, height, o.panel, first.box, top, s.kn, runFacts));
  render::VideoSettings settings;
  settings.width = width;
  settings.height = height;
  settings.fps = o.fps;
  settings.lateAudio = o.audio;
  render::VideoEncoder encoder(v.out, settings);

  // Live versions of the offline rules (ui/live_view.hpp).
  const double frameDt = s.frameInterval;
  Series series;
  std::vector<double> frameTimes;
  std::vector<float> values(n);
  LiveColouring colouring(n, mode, o.modeBand, runFacts.chain, frameDt);
  facts.rangeMin = 1e300;
  double peak = 0.0;
  for (LiveFrame f = std::move(first); !f.last; f = queue.pop()) {
    const auto busyFrom = std::chrono::steady_clock::now();
    series.time.insert(series.time.end(), f.rows.time.begin(), f.rows.time.end());
    series.vz.insert(series.vz.end(), f.rows.vz.begin(), f.rows.vz.end());
    series.ke.insert(series.ke.end(), f.rows.ke.begin(), f.rows.ke.end());
    const bool needSpectra = o.panel || mode == render::ColourMode::ModeFilter;
    const RunningSpectra spectra = needSpectra ? runningSpectra(series, series.time.size(), runFacts.chain) : RunningSpectra{};
    if (spectra.peakVz > 0.0) peak = spectra.peakVz;
    const double range = colouring.colour(f.time, f.x, f.v, f.fixed, series, peak, top, o.range.value_or(0.0), values);
    const std::string& label = colouring.label();
    facts.rangeMin = std::min(facts.rangeMin, range);
    facts.rangeMax = std::max(facts.rangeMax, range);
    encoder.addFrame(composer.draw(f.time, f.x, values, radius, f.fixed, range,
                                   o.panel ? spectra : RunningSpectra{}, label).data());
    frameTimes.push_back(f.time);
    facts.trackFrequencies.push_back(peak);
    busy += std::chrono::duration<double>(std::chrono::steady_clock::now() - busyFrom).count();
  }
  std::vector<float> soundtrack;
  double grainUnits = 0.0;
  if (o.audio) {
    grainUnits = peak > 0.0 ? 4.0 / peak : 1.0;
    soundtrack = sound::granularTrack(series.vz, series.time, frameTimes, o.fps,
                                      sound::PhysicalScale{o.diameter, kGravity}, grainUnits, peak);
  }
  encoder.finish(o.audio ? &soundtrack : nullptr);
  describeLiveVideo(o, v, frameTimes, peak, facts);
  facts.renderer = composer.description();
  facts.audio = audioNote(o, grainUnits);
  facts.panelWidth = composer.panelWidth();
}

int renderScene(const RenderOptions& o) {
  int width = 0, height = 0;
  parseSize(o, width, height);
  render::parseCameraPreset(o.camera);  // a bad --camera or --color fails before any work
  render::parseColourMode(o.colour);
  const SceneVideo v = sceneVideo(o);
  const scene::Scene& s = v.scene;
  run::catchStopSignals();  // TERM, INT, HUP: the run checkpoints at its next chunk, the video is closed
  run::StageProgress progress;
  run::Runner runner(s, v.dir, &progress);  // every parameter is checked before anything is written
  fs::create_directories(v.dir);
  for (const auto& f : run::outputFiles()) fs::remove(v.dir / f);

  FrameQueue queue;
  PipelineObserver observer(queue, s);
  // On few cores the engine and the renderer (llvmpipe's and x264's threads) would contend: while a video is
  // drawn the run stage uses one engine thread fewer than the machine has (measured on 2 cores: 19.6 s for
  // what takes 11 s to simulate and 15 s to render one after the other).
  const int cores = static_cast<int>(std::max(2u, std::thread::hardware_concurrency()));
  runner.setObserver(&observer, o.threads > 0 ? o.threads : std::min(static_cast<int>(s.threads), cores - 1));
  VideoFacts facts;
  double renderBusy = 0.0;
  std::thread renderThread([&] {
    try {
      drawLive(queue, o, v, width, height, facts, renderBusy);
    } catch (...) {
      queue.fail(std::current_exception());
    }
  });

  const auto started = std::chrono::steady_clock::now();
  try {
    const run::RunResult result = runner.run();
    endDrawing(queue, renderThread);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    double runStage = 0.0;
    for (const auto& st : result.stages) {
      if (st.name == "run") runStage = st.wallSeconds;
    }
    fmt::print("pipeline: {} frames drawn and encoded beside the simulation: render thread busy {:.1f} s; "
               "run stage {:.1f} s; whole job {:.1f} s\n",
               facts.frames, renderBusy, runStage, wall);
  } catch (const run::Stopped& stop) {
    // The run saved its checkpoint: the frames drawn so far become a whole video (encoder finished, sidecar).
    endDrawing(queue, renderThread);
    std::string video = "; no frame was drawn yet, so no video was written";
    if (facts.frames > 0) {
      writeSidecar(o, width, height, facts);
      video = fmt::format("; the video of the {} frames drawn so far (t = {:.4g} to {:.4g}) is closed in {} with its .json",
                          facts.frames, facts.t0, facts.t1, v.out.string());
    }
    throw run::Stopped(stop.signal, stop.saved + video,
                       stop.resume + ", then the whole video: booming render " + v.dir.string() +
                           (o.output.empty() ? std::string() : " -o " + v.out.string()) + " --force");
  } catch (...) {
    if (renderThread.joinable()) {
      LiveFrame end;
      end.last = true;
      try {
        queue.push(std::move(end));
      } catch (...) {
      }
      renderThread.join();
    }
    throw;
  }
  warnIfAliased(facts.modeFrequency, facts.frameDt);
  writeSidecar(o, width, height, facts);
  return 0;
}

// Renders options.source: a folder or a scene (see above).
int renderCommand(const RenderOptions& o) {
  const fs::path source(o.source);
  if (fs::is_directory(source)) {
    if (!fs::exists(source / "trajectory.h5")) {
      throw render::RenderError(source.string() + " holds no trajectory.h5: run a scene with output.frame_interval > 0, "
                                                  "or render a scene directly (booming render SCENE)");
    }
    if (!o.overrides.empty()) throw render::RenderError("--set applies to a scene, not to a finished run's folder");
    return renderFolder(o, source);
  }
  return renderScene(o);
}

}  // namespace

Command addRender(CLI::App& cli) {
  auto o = std::make_shared<RenderOptions>();
  auto* cmd = cli.add_subcommand("render", "An MP4 video of the bed (colour by vz): of a finished run's "
                                           "trajectory.h5, or of a scene simulated and rendered at once");
  cmd->add_option("source", o->source,
                  "A run folder with trajectory.h5, or a scene (shipped name or TOML file) to simulate")
      ->required();
  cmd->add_option("--set", o->overrides, "A scene: override a key (repeatable)");
  cmd->add_option("--run-dir", o->runDir, "A scene: its run's folder (default recordings/<scene>/)");
  cmd->add_option("-o,--output", o->output, "Video file (default <run folder>/video.mp4)");
  cmd->add_option("--camera", o->camera, "side | oblique | top")->capture_default_str();
  cmd->add_option("--color", o->colour,
                  "vz | speed | vx | height | mobile | mode (vz band-passed around the mode frequency)")
      ->capture_default_str();
  cmd->add_option("--mode-band", o->modeBand, "The mode filter's bandwidth as a fraction of the mode frequency")
      ->capture_default_str()
      ->check(CLI::Range(0.02, 1.5));
  cmd->add_option("--size", o->size, "WIDTHxHEIGHT (even)")->capture_default_str();
  cmd->add_option("--fps", o->fps, "Video frames per second (one trajectory frame each)")->capture_default_str();
  cmd->add_option("--range", o->range, "Colour range (default: an envelope of the 80th percentile of |value|)");
  cmd->add_option("--orbit", o->orbit, "Turn the camera about the vertical, degrees");
  cmd->add_option("--zoom", o->zoom, "Zoom factor (> 1 closer)");
  cmd->add_flag("--force", o->force, "Replace an existing video");
  cmd->add_flag("!--no-panel", o->panel, "Leave out the spectrum panel");
  cmd->add_flag("--audio", o->audio,
                "Add a soundtrack: the bed's vz at the physical scale of --diameter, in sync with the picture");
  cmd->add_option("--diameter", o->diameter, "Grain diameter d for the panel's Hz and N/m, m")
      ->capture_default_str()
      ->check(CLI::Range(1e-7, 1.0));
  return {cmd, [o](const Globals& g) {
            g.applyAccuracy(o->overrides);
            if (g.threadsGiven) o->threads = g.threads;
            return renderCommand(*o);
          }};
}

}  // namespace booming::app::commands

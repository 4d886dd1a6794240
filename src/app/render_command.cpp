#include "app/render_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/spectrum.hpp"
#include "app/progress.hpp"
#include "core/protocol.hpp"
#include "scene/scene.hpp"
#include "sound/sonify.hpp"
#include "ui/imgui_gl.hpp"
#include "ui/spectrum_panel.hpp"
#include "io/h5md.hpp"
#include "io/text_file.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/gl_context.hpp"
#include "render/sphere_renderer.hpp"
#include "render/video_encoder.hpp"

namespace booming::app {

namespace fs = std::filesystem;

namespace {

// The colour range follows the bulk of the bed, not its fastest grains: a few grains bouncing on the surface
// would otherwise take the whole scale and leave the in-phase motion of the bulk white.
constexpr double kPercentile = 0.8;

double valueOf(render::ColourMode mode, std::size_t i, const std::vector<float>& x, const std::vector<float>& v) {
  switch (mode) {
    case render::ColourMode::VerticalVelocity: return v[3 * i + 2];
    case render::ColourMode::DownslopeVelocity: return v[3 * i];
    case render::ColourMode::Speed: return std::sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
    case render::ColourMode::Height: return x[3 * i + 2];
    case render::ColourMode::MobileFixed: return 0.0;
  }
  return 0.0;
}

}  // namespace

int renderRun(const RenderOptions& o) {
  int width = 0, height = 0;
  if (std::sscanf(o.size.c_str(), "%dx%d", &width, &height) != 2) {
    throw render::RenderError("--size must be WIDTHxHEIGHT, e.g. 1280x720, not '" + o.size + "'");
  }
  const render::CameraPreset preset = render::parseCameraPreset(o.camera);
  const render::ColourMode mode = render::parseColourMode(o.colour);
  const io::TrajectoryReader trajectory(o.dir / "trajectory.h5");
  if (trajectory.frames() == 0) throw render::RenderError((o.dir / "trajectory.h5").string() + " holds no frames");
  const fs::path out = o.output.empty() ? o.dir / "video.mp4" : o.output;
  if (fs::exists(out) && !o.force) {
    throw render::RenderError(out.string() + " exists: choose another -o or pass --force to replace it");
  }
  const std::size_t n = trajectory.grains();
  const auto& fixed = trajectory.fixed();
  std::vector<float> x, v;

  // Colour range: a fixed --range, or an envelope that follows the bed's agitation: the 80th percentile of
  // |value| per frame, maximised over a window of +-2 mode periods (so the in-phase flashing of the mode
  // keeps its contrast while it decays, and a single frame near the turning point is not rescaled).
  double top = 1.0;
  trajectory.frame(0, x, v);
  for (std::size_t i = 0; i < n; ++i) top = std::max(top, static_cast<double>(x[3 * i + 2]) + trajectory.radius()[i]);
  std::vector<double> percentile(trajectory.frames(), 1.0);
  if (!o.range && mode != render::ColourMode::Height) {
    std::vector<double> magnitudes;
    for (std::size_t k = 0; k < trajectory.frames(); ++k) {
      trajectory.frame(k, x, v);
      magnitudes.clear();
      for (std::size_t i = 0; i < n; ++i) {
        if (!fixed[i]) magnitudes.push_back(std::abs(valueOf(mode, i, x, v)));
      }
      percentile[k] = render::robustRange(std::move(magnitudes), kPercentile);
    }
  }

  const auto& times = trajectory.times();
  const double frameDt = times.size() > 1 ? (times.back() - times.front()) / static_cast<double>(times.size() - 1) : 0.0;
  std::optional<double> modeFrequency = io::readJsonNumber(o.dir / "analysis.json", "refined_frequency");
  if (!modeFrequency) modeFrequency = io::readJsonNumber(o.dir / "summary.json", "chain_mode_frequency");
  double framesPerPeriod = 0.0;
  if (modeFrequency && *modeFrequency > 0.0 && frameDt > 0.0) {
    framesPerPeriod = 1.0 / (*modeFrequency * frameDt);
    if (framesPerPeriod < 8.0) {
      fmt::print(stderr, "warning: {:.1f} frames per period of the mode at f = {:.3f} sqrt(g/d): the video under-"
                         "resolves it (8 or more wanted); lower output.frame_interval\n",
                 framesPerPeriod, *modeFrequency);
    }
  }

  const auto window = static_cast<std::ptrdiff_t>(std::ceil(2.0 * std::max(framesPerPeriod, 4.0)));
  auto rangeAt = [&](std::size_t k) {
    if (o.range) return *o.range;
    if (mode == render::ColourMode::Height) return top;
    const auto from = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, static_cast<std::ptrdiff_t>(k) - window));
    const auto to = std::min(percentile.size(), k + static_cast<std::size_t>(window) + 1);
    return *std::max_element(percentile.begin() + static_cast<std::ptrdiff_t>(from),
                             percentile.begin() + static_cast<std::ptrdiff_t>(to));
  };
  double rangeMin = 1e300, rangeMax = 0.0;

  // The spectrum panel: the series up to each frame, and the run's parameters from its state.
  const bool panel = o.panel && fs::exists(o.dir / "series.h5") && fs::exists(o.dir / "state.h5");
  io::SeriesColumn vzSeries, keSeries;
  ui::SpectrumPanelData panelData;
  std::string sceneLine, stiffnessLine;
  if (panel) {
    vzSeries = io::readSeries(o.dir / "series.h5", "vz_bed");
    keSeries = io::readSeries(o.dir / "series.h5", "ke_translational");
    const io::SavedState state = io::readState(o.dir / "state.h5");
    const scene::Scene s = scene::parseScene(state.scene, (o.dir / "state.h5").string());
    const double layers = core::layerCount(state.particles, state.box);
    panelData.chain = core::chainModeFrequency(s.kn, std::max(1.0, layers));
    panelData.maxFrequency = 2.5 * panelData.chain;
    panelData.diameter = o.diameter;
    panelData.hertzPerUnit = std::sqrt(9.81 / o.diameter);
    const double newtonsPerMetre = s.kn * 2500.0 * 3.14159265358979 * o.diameter * o.diameter * 9.81 / 6.0;
    sceneLine = fmt::format("{}: N = {}, nL = {:.1f}, theta = {:g} deg", s.name, state.particles.size(), layers,
                            s.finalTheta());
    stiffnessLine = fmt::format("kn = {:g} mg/d = {:.3g} N/m (glass), e_n = {:g}", s.kn, newtonsPerMetre,
                                s.restitution);
  }
  const int panelWidth = panel ? 2 * static_cast<int>(0.2 * width) : 0;
  const int viewWidth = width - panelWidth;

  render::OffscreenContext context(width, height);
  render::SphereRenderer renderer;
  std::unique_ptr<ui::ImGuiLayer> imgui;
  if (panel) imgui = std::make_unique<ui::ImGuiLayer>(width, height, height >= 600 ? 18.0f : 13.0f);
  const core::Box& box = trajectory.box();
  const render::Camera camera = render::frameCell(preset, static_cast<float>(box.lx), static_cast<float>(box.ly),
                                                  static_cast<float>(top), static_cast<float>(viewWidth) / height,
                                                  o.orbit, o.zoom);
  render::VideoSettings settings;
  settings.width = width;
  settings.height = height;
  settings.fps = o.fps;
  std::vector<float> soundtrack;
  double grainUnits = 0.0;
  if (o.audio) {
    if (!fs::exists(o.dir / "series.h5")) {
      throw render::RenderError((o.dir / "series.h5").string() + " is missing: --audio plays the run's series");
    }
    const io::SeriesColumn vz = io::readSeries(o.dir / "series.h5", "vz_bed");
    // Grains of 4 periods of the mode (or 1 sqrt(d/g) when no frequency is known).
    grainUnits = modeFrequency && *modeFrequency > 0.0 ? 4.0 / *modeFrequency : 1.0;
    soundtrack = sound::granularTrack(vz.value, vz.time, times, o.fps, sound::PhysicalScale{o.diameter, 9.81}, grainUnits,
                                      modeFrequency.value_or(0.0));
    settings.audio = &soundtrack;
  }
  render::VideoEncoder encoder(out, settings);
  render::SphereBatch batch;
  batch.xyzr.resize(4 * n);
  batch.rgba.resize(4 * n);
  std::vector<std::uint8_t> pixels;
  render::RenderStyle style;
  ProgressBar progress("render", static_cast<std::int64_t>(trajectory.frames()), static_cast<std::int64_t>(n));
  for (std::size_t k = 0; k < trajectory.frames(); ++k) {
    trajectory.frame(k, x, v);
    const double range = rangeAt(k);
    rangeMin = std::min(rangeMin, range);
    rangeMax = std::max(rangeMax, range);
    for (std::size_t i = 0; i < n; ++i) {
      batch.xyzr[4 * i] = x[3 * i];
      batch.xyzr[4 * i + 1] = x[3 * i + 1];
      batch.xyzr[4 * i + 2] = x[3 * i + 2];
      batch.xyzr[4 * i + 3] = static_cast<float>(trajectory.radius()[i]);
      render::Rgba c = render::kFixedGray;
      if (!fixed[i]) {
        const double value = valueOf(mode, i, x, v);
        c = mode == render::ColourMode::MobileFixed ? render::Rgba{230, 180, 90, 255}
            : render::isSigned(mode)                ? render::diverging(value, range)
                                                    : render::sequential(value, range);
      }
      std::copy(c.begin(), c.end(), batch.rgba.begin() + static_cast<std::ptrdiff_t>(4 * i));
    }
    renderer.render(batch, camera, viewWidth, height, style, static_cast<float>(box.lx), static_cast<float>(box.ly),
                    static_cast<float>(top), panelWidth);
    if (panel) {
      std::size_t m = 0;
      while (m < vzSeries.time.size() && vzSeries.time[m] <= times[k] + 1e-9) ++m;
      panelData.frequency.clear();
      panelData.powerVz.clear();
      panelData.powerKe.clear();
      panelData.peakVz = panelData.peakKe = 0.0;
      if (m >= 256) {
        const std::vector<double> vzPart(vzSeries.value.begin(), vzSeries.value.begin() + static_cast<std::ptrdiff_t>(m));
        const std::vector<double> kePart(keSeries.value.begin(), keSeries.value.begin() + static_cast<std::ptrdiff_t>(m));
        const double dt = (vzSeries.time[m - 1] - vzSeries.time[0]) / static_cast<double>(m - 1);
        const std::size_t segment = analysis::segmentLengthFor(m, 6);
        const analysis::Spectrum sv = analysis::welch(vzPart, dt, segment);
        const analysis::Spectrum se = analysis::welch(kePart, dt, segment);
        panelData.frequency = sv.frequency;
        panelData.powerVz = sv.power;
        panelData.powerKe = se.power;
        panelData.peakVz = analysis::findPeak(sv, 0.1 * panelData.chain, 2.4 * panelData.chain).frequency;
        panelData.peakKe = analysis::findPeak(se, 0.2 * panelData.chain, 2.4 * panelData.chain).frequency;
      }
      panelData.overlay = {fmt::format("t = {:.2f} sqrt(d/g) = {:.4f} s (d = {:.0f} um)", times[k],
                                       times[k] / panelData.hertzPerUnit, o.diameter * 1e6),
                           sceneLine, stiffnessLine,
                           panelData.peakVz > 0.0
                               ? fmt::format("peak f_v = {:.2f} sqrt(g/d) = {:.0f} Hz", panelData.peakVz,
                                             panelData.peakVz * panelData.hertzPerUnit)
                               : std::string("spectrum: collecting samples"),
                           };
      panelData.colourRange = render::isSigned(mode) ? range : 0.0;
      panelData.colourLabel = fmt::format("{}, sqrt(gd) (grain colours; base gray)",
                                          mode == render::ColourMode::VerticalVelocity ? "vz (up +)" : "vx (downslope +)");
      imgui->frame([&] {
        ui::drawSpectrumPanel(ImVec2(0.0f, 0.0f), ImVec2(static_cast<float>(panelWidth), static_cast<float>(height)),
                              panelData);
      });
    }
    context.readPixels(pixels);
    encoder.addFrame(pixels.data());
    progress.update(static_cast<std::int64_t>(k + 1), times[k]);
  }
  encoder.finish();
  progress.finish(times.back());

  const fs::path sidecar = fs::path(out).replace_extension(".json");
  io::writeTextAtomically(sidecar, fmt::format(
        "{{\n  \"video\": \"{}\",\n  \"frames\": {},\n  \"fps\": {},\n  \"size\": [{}, {}],\n"
        "  \"view_columns\": [{}, {}],\n"
        "  \"simulated_time\": [{}, {}],\n  \"simulated_time_per_frame\": {:.6g},\n"
        "  \"simulated_time_per_video_second\": {:.6g},\n  \"mode_frequency\": {},\n"
        "  \"frames_per_mode_period\": {:.3f},\n  \"camera\": \"{}\",\n  \"colour\": \"{}\",\n"
        "  \"colour_range\": [{:.6g}, {:.6g}],\n  \"colour_scale\": \"{}\",\n  \"colour_map\": \"{}\",\n"
        "  \"renderer\": \"{}\",\n"
        "  \"audio\": \"{}\",\n"
        "  \"units\": \"time sqrt(d/g), velocity sqrt(g d), frequency sqrt(g/d)\"\n}}\n",
        out.filename().string(), trajectory.frames(), o.fps, width, height, panelWidth, width, times.front(),
        times.back(), frameDt,
        frameDt * o.fps, modeFrequency.value_or(0.0), framesPerPeriod, o.camera, o.colour, rangeMin, rangeMax,
        o.range ? "fixed (--range)"
                : fmt::format("envelope: {:.0f}th percentile of |value| per frame, maximised over +-{} frames", 100 * kPercentile, window),
        render::isSigned(mode) ? "diverging: blue -range, white 0, red +range; fixed grains gray"
                               : "sequential: dark blue 0 to yellow range; fixed grains gray",
        context.description(),
        o.audio ? fmt::format("AAC mono 48 kHz: vz_bed at the physical scale of d = {:g} m (1 sqrt(g/d) = {:.1f} Hz), "
                              "Hann grains of {:.3g} sqrt(d/g) around the frame shown, overlap-added with waveform-similarity alignment (WSOLA)",
                              o.diameter, std::sqrt(9.81 / o.diameter), grainUnits)
                : std::string("none")));
  fmt::print("wrote {} ({} frames at {} fps, {:.4g} sqrt(d/g) per video second) and {}\n", out.string(),
             trajectory.frames(), o.fps, frameDt * o.fps, sidecar.filename().string());
  return 0;
}

}  // namespace booming::app

#pragma once
// What a video frame and the explorer's view share: the colour values of the grains, the colour range, the
// running spectra behind the spectrum panel, the causal mode filter, and the composer that draws the bed
// (culled ray-cast impostors) beside the panel into an OSMesa framebuffer it owns (so it lives on the
// thread that draws). Used by `booming render` (offline and live) and `booming explore`.
#include <cstdint>
#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "analysis/band_pass.hpp"
#include "core/engine.hpp"
#include "core/particles.hpp"
#include "render/camera.hpp"
#include "render/colormap.hpp"
#include "render/gl_context.hpp"
#include "render/sphere_renderer.hpp"
#include "scene/scene.hpp"
#include "ui/imgui_gl.hpp"
#include "ui/spectrum_panel.hpp"

namespace booming::ui {

// The colour range follows the bulk of the bed, not its fastest grains: a few grains bouncing on the surface
// would otherwise take the whole scale and leave the in-phase motion of the bulk white.
// The mode filter leaves little but the mode, whose amplitude grows towards the surface: a higher percentile
// keeps the top layers from saturating, so the growth stays visible.
inline constexpr double kPercentile = 0.8;
inline constexpr double kModePercentile = 0.95;
inline constexpr double kGravity = 9.81;  // m/s^2, for the physical units of the panel and the sound

// The value that colours grain i (the mode filter colours by vz, band-passed by the caller).
float valueOf(render::ColourMode mode, std::size_t i, const std::vector<float>& x, const std::vector<float>& v);

// The `percentile` of |value| over the mobile grains.
double percentileOf(const std::vector<float>& values, const std::vector<std::uint8_t>& fixed, std::vector<double>& scratch,
                    double percentile);

// The series behind the panel, growing with the run.
struct Series {
  std::vector<double> time, vz, ke;
};

// Running spectra of the first m rows of a series: what the panel shows and where the mode filter centres.
// The peaks are searched from `lowest` times the chain model's frequency up to 2.4 times it.
struct RunningSpectra {
  std::vector<double> frequency, powerVz, powerKe;
  double peakVz = 0.0, peakKe = 0.0;
};
RunningSpectra runningSpectra(const Series& s, std::size_t m, double chain, double lowest = 0.1);

// What a frame shows besides the grains: the run's parameters for the panel's text.
struct RunFacts {
  std::string sceneLine, stiffnessLine;  // stiffnessLine has a {} for the N/m of glass at the chosen d
  double chain = 0.0;                    // the chain model's mode frequency, sqrt(g/d)
};
// The panel's two lines of facts: a run's name, grains, layers, chain-model frequency, theta (degrees), kn and e_n.
RunFacts factsOf(const std::string& name, std::size_t grains, double layers, double chain, double theta, double kn,
                 double restitution);
// The same for a scene whose grains are these.
RunFacts factsOf(const scene::Scene& s, const core::Particles& particles, const core::Box& box);

std::string colourLabel(render::ColourMode mode, double modeFrequency, double band);

// Positions wrapped into the cell and velocities, as float triplets (as trajectory.h5 stores them).
void copyGrains(const core::Particles& p, const core::Box& box, std::vector<float>& x, std::vector<float>& v);

// The live colouring rules: the envelope looks back only (the last 4 mode periods), and the mode filter is
// causal, centred on the running spectrum's peak of the last 8 periods (the chain model's until the spectrum
// has samples), its design following the peak as it moves. One call per frame, frames `frameDt` apart.
class LiveColouring {
 public:
  LiveColouring(std::size_t grains, render::ColourMode mode, double band, double chain, double frameDt);
  // Colour values of this frame into `values`, and the range to colour them with (fixed when range > 0).
  // series: the rows up to the frame; peak: the whole series' peak f_v (0: none yet); top: the bed's height.
  double colour(double time, const std::vector<float>& x, const std::vector<float>& v,
                const std::vector<std::uint8_t>& fixed, const Series& series, double peak, double top, double fixedRange,
                std::vector<float>& values);
  void setMode(render::ColourMode mode);
  render::ColourMode mode() const { return m_mode; }
  double centre() const { return m_centre; }
  const std::string& label() const { return m_label; }

 private:
  render::ColourMode m_mode;
  double m_band, m_chain, m_frameDt;
  analysis::BandPassBank m_bank;
  double m_centre = 0.0;
  std::string m_label;
  std::vector<double> m_percentiles, m_scratch;
};

// Hooks of a composer's frame: `feed` runs just before ImGui's new frame (input), `build` inside it after
// the panel (further windows).
struct ComposerHooks {
  float deltaSeconds = 1.0f / 30.0f;
  std::function<void()> feed;
  std::function<void()> build;
};

// Draws frames: the bed on the right, the spectrum panel on the left (when shown), and any further ImGui
// windows a caller builds (the explorer's controls), into its own OSMesa framebuffer.
class FrameComposer {
 public:
  struct Setup {
    int width = 1280, height = 720;
    render::CameraPreset preset = render::CameraPreset::Side;
    render::ColourMode mode = render::ColourMode::VerticalVelocity;
    float orbit = 0.0f, zoom = 1.0f;
    bool panel = true;
    bool imgui = false;        // an ImGui layer even without the panel (the explorer's windows)
    core::Box box;
    double top = 1.0;
    double diameter = 200e-6;  // m
    double kn = 0.0;           // mg/d
    RunFacts facts;
  };

  explicit FrameComposer(const Setup& s);

  int panelWidth() const { return m_setup.panel ? m_panelWidth : 0; }
  int viewWidth() const { return m_setup.width - panelWidth() - m_reservedRight; }
  // Columns at the right kept free of the bed (the explorer's controls stand there), pixels.
  void setReservedRight(int pixels) { m_reservedRight = std::clamp(pixels, 0, m_setup.width / 2); }
  std::string description() const { return m_context.description(); }
  void setPanel(bool shown) { m_setup.panel = shown && m_imgui; }
  void setCamera(const render::Camera& camera) { m_camera = camera; }
  void setMode(render::ColourMode mode) { m_setup.mode = mode; }
  void setDiameter(double diameter);
  void setStiffness(double kn);
  void setFacts(const RunFacts& facts);
  const Setup& setup() const { return m_setup; }

  using Hooks = ComposerHooks;
  // One frame: positions x (3 per grain, d), colour values, radii, fixed flags, the colour range, and the
  // running spectra for the panel. Returns the RGBA pixels (rows from the top).
  const std::vector<std::uint8_t>& draw(double time, const std::vector<float>& x, const std::vector<float>& values,
                                        const std::vector<double>& radius, const std::vector<std::uint8_t>& fixed,
                                        double range, const RunningSpectra& spectra, const std::string& label,
                                        const Hooks& hooks = {});

 private:
  Setup m_setup;
  int m_panelWidth;
  int m_reservedRight = 0;
  render::OffscreenContext m_context;
  render::SphereRenderer m_renderer;
  render::Camera m_camera;
  render::RenderStyle m_style;
  std::unique_ptr<ui::ImGuiLayer> m_imgui;
  ui::SpectrumPanelData m_panel;
  std::string m_stiffnessLine;
  render::SphereBatch m_batch;
  std::vector<std::uint8_t> m_pixels;
};

// A frame size "WIDTHxHEIGHT" (--size of render and explore): even (H.264's 4:2:0) and at least 160x120.
// Throws std::invalid_argument naming the rule and the text.
std::pair<int, int> parseFrameSize(const std::string& text);

}  // namespace booming::ui

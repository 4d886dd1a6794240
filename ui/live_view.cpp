#include "ui/live_view.hpp"

#include <cstdio>
#include <stdexcept>

#include <numbers>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/spectrum.hpp"
#include "core/protocol.hpp"

namespace booming::ui {

float valueOf(render::ColourMode mode, std::size_t i, const std::vector<float>& x, const std::vector<float>& v) {
  switch (mode) {
    case render::ColourMode::VerticalVelocity:
    case render::ColourMode::ModeFilter: return v[3 * i + 2];
    case render::ColourMode::DownslopeVelocity: return v[3 * i];
    case render::ColourMode::Speed: return std::sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
    case render::ColourMode::Height: return x[3 * i + 2];
    case render::ColourMode::MobileFixed: return 0.0f;
  }
  return 0.0f;
}

double percentileOf(const std::vector<float>& values, const std::vector<std::uint8_t>& fixed, std::vector<double>& scratch,
                    double percentile) {
  scratch.clear();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!fixed[i]) scratch.push_back(std::abs(values[i]));
  }
  return render::robustRange(scratch, percentile);
}

RunningSpectra runningSpectra(const Series& s, std::size_t m, double chain, double lowest) {
  RunningSpectra r;
  if (m < 256) return r;
  const std::vector<double> vz(s.vz.begin(), s.vz.begin() + static_cast<std::ptrdiff_t>(m));
  const std::vector<double> ke(s.ke.begin(), s.ke.begin() + static_cast<std::ptrdiff_t>(m));
  const double dt = (s.time[m - 1] - s.time[0]) / static_cast<double>(m - 1);
  const std::size_t segment = analysis::segmentLengthFor(m, 6);
  const analysis::Spectrum sv = analysis::welch(vz, dt, segment);
  const analysis::Spectrum se = analysis::welch(ke, dt, segment);
  r.frequency = sv.frequency;
  r.powerVz = sv.power;
  r.powerKe = se.power;
  r.peakVz = analysis::findPeak(sv, lowest * chain, 2.4 * chain).frequency;
  r.peakKe = analysis::findPeak(se, 2.0 * lowest * chain, 2.4 * chain).frequency;
  return r;
}

RunFacts factsOf(const std::string& name, std::size_t grains, double layers, double chain, double theta, double kn,
                 double restitution) {
  RunFacts f;
  f.chain = chain;
  f.sceneLine = fmt::format("{}: N = {}, nL = {:.1f}, theta = {:.4g} deg", name, grains, layers, theta);
  f.stiffnessLine = fmt::format("kn = {:g} mg/d = {{:.3g}} N/m (glass), e_n = {:g}", kn, restitution);
  return f;
}

RunFacts factsOf(const scene::Scene& s, const core::Particles& particles, const core::Box& box) {
  const double layers = core::layerCount(particles, box);
  return factsOf(s.name, particles.size(), layers, core::chainModeFrequency(s.contact(), std::max(1.0, layers)), s.finalTheta(),
                 s.kn, s.restitution);
}

std::string colourLabel(render::ColourMode mode, double modeFrequency, double band) {
  switch (mode) {
    case render::ColourMode::VerticalVelocity: return "vz (up +), sqrt(gd) (grain colours; base gray)";
    case render::ColourMode::DownslopeVelocity: return "vx (downslope +), sqrt(gd) (grain colours; base gray)";
    case render::ColourMode::ModeFilter:
      return fmt::format("vz band-passed at {:.2f} +- {:.2f} sqrt(g/d), sqrt(gd)", modeFrequency, 0.5 * band * modeFrequency);
    default: return "";
  }
}

void copyGrains(const core::Particles& p, const core::Box& box, std::vector<float>& x, std::vector<float>& v) {
  const std::size_t n = p.size();
  x.resize(3 * n);
  v.resize(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    x[3 * i] = static_cast<float>(p.x[i] - box.lx * std::floor(p.x[i] / box.lx));
    x[3 * i + 1] = static_cast<float>(p.y[i] - box.ly * std::floor(p.y[i] / box.ly));
    x[3 * i + 2] = static_cast<float>(p.z[i]);
    v[3 * i] = static_cast<float>(p.vx[i]);
    v[3 * i + 1] = static_cast<float>(p.vy[i]);
    v[3 * i + 2] = static_cast<float>(p.vz[i]);
  }
}

// --- live colouring ----------------------------------------------------------------------------------------

LiveColouring::LiveColouring(std::size_t grains, render::ColourMode mode, double band, double chain, double frameDt)
    : m_mode(mode), m_band(band), m_chain(chain), m_frameDt(frameDt), m_bank(grains),
      m_label(colourLabel(mode, chain, band)) {}

void LiveColouring::setMode(render::ColourMode mode) {
  if (mode == m_mode) return;
  m_mode = mode;
  m_bank.reset();
  m_centre = 0.0;
  m_percentiles.clear();
  m_label = colourLabel(mode, m_chain, m_band);
}

double LiveColouring::colour(double time, const std::vector<float>& x, const std::vector<float>& v,
                             const std::vector<std::uint8_t>& fixed, const Series& series, double peak, double top,
                             double fixedRange, std::vector<float>& values) {
  const std::size_t n = fixed.size();
  values.resize(n);
  for (std::size_t i = 0; i < n; ++i) values[i] = valueOf(m_mode, i, x, v);
  if (m_mode == render::ColourMode::ModeFilter) {
    double local = peak;  // the centre: the peak of the last 8 periods (causal)
    if (peak > 0.0 && series.time.size() >= 16) {
      local = analysis::peakTrack(series.vz, series.time, {time}, 8.0 / peak, 0.0, peak / 1.6, 1.6 * peak, peak)[0];
    }
    const double want = std::min(local > 0.0 ? local : m_chain, 0.4 / m_frameDt);
    if (std::abs(want - m_centre) > 0.02 * want) {
      m_centre = want;
      m_bank.setDesign(analysis::designBandPass(m_centre, m_band * m_centre, 1.0 / m_frameDt));
      m_label = colourLabel(m_mode, m_centre, m_band);
    }
    m_bank.step(values.data());
  }
  m_percentiles.push_back(percentileOf(values, fixed, m_scratch,
                                       m_mode == render::ColourMode::ModeFilter ? kModePercentile : kPercentile));
  if (fixedRange > 0.0) return fixedRange;
  if (m_mode == render::ColourMode::Height) return top;
  const double periodFrames = 1.0 / (std::max(peak > 0.0 ? peak : m_chain, 1e-6) * m_frameDt);
  const auto window = static_cast<std::size_t>(std::ceil(4.0 * std::max(periodFrames, 4.0)));
  if (m_percentiles.size() > 4 * window) m_percentiles.erase(m_percentiles.begin(), m_percentiles.end() - static_cast<std::ptrdiff_t>(window));
  return *std::max_element(m_percentiles.end() - static_cast<std::ptrdiff_t>(std::min(window, m_percentiles.size())),
                           m_percentiles.end());
}

// --- the composer ------------------------------------------------------------------------------------------

FrameComposer::FrameComposer(const Setup& s)
    : m_setup(s),
      m_panelWidth(2 * static_cast<int>(0.2 * s.width)),
      m_context(s.width, s.height),
      m_camera(render::frameCell(s.preset, static_cast<float>(s.box.lx), static_cast<float>(s.box.ly),
                                 static_cast<float>(s.top), static_cast<float>(viewWidth()) / s.height, s.orbit, s.zoom)) {
  if (s.panel || s.imgui) m_imgui = std::make_unique<ui::ImGuiLayer>(s.width, s.height, s.height >= 600 ? 18.0f : 13.0f);
  m_panel.chain = s.facts.chain;
  m_panel.maxFrequency = 2.5 * s.facts.chain;
  setDiameter(s.diameter);
}

void FrameComposer::setDiameter(double diameter) {
  m_setup.diameter = diameter;
  m_panel.diameter = diameter;
  m_panel.hertzPerUnit = std::sqrt(kGravity / diameter);
  setStiffness(m_setup.kn);
}

void FrameComposer::setStiffness(double kn) {
  m_setup.kn = kn;
  const double newtonsPerMetre = kn * 2500.0 * std::numbers::pi * m_setup.diameter * m_setup.diameter * kGravity / 6.0;
  m_stiffnessLine = fmt::format(fmt::runtime(m_setup.facts.stiffnessLine), newtonsPerMetre);
}

void FrameComposer::setFacts(const RunFacts& facts) {
  m_setup.facts = facts;
  m_panel.chain = facts.chain;
  m_panel.maxFrequency = 2.5 * facts.chain;
  setStiffness(m_setup.kn);
}

const std::vector<std::uint8_t>& FrameComposer::draw(double time, const std::vector<float>& x,
                                                     const std::vector<float>& values, const std::vector<double>& radius,
                                                     const std::vector<std::uint8_t>& fixed, double range,
                                                     const RunningSpectra& spectra, const std::string& label,
                                                     const Hooks& hooks) {
  const std::size_t n = radius.size();
  m_batch.xyzr.resize(4 * n);
  m_batch.rgba.resize(4 * n);
  const render::ColourMode mode = m_setup.mode;
  for (std::size_t i = 0; i < n; ++i) {
    m_batch.xyzr[4 * i] = x[3 * i];
    m_batch.xyzr[4 * i + 1] = x[3 * i + 1];
    m_batch.xyzr[4 * i + 2] = x[3 * i + 2];
    m_batch.xyzr[4 * i + 3] = static_cast<float>(radius[i]);
    render::Rgba c = render::kFixedGray;
    if (!fixed[i]) {
      c = mode == render::ColourMode::MobileFixed ? render::Rgba{230, 180, 90, 255}
          : render::isSigned(mode)                ? render::diverging(values[i], range)
                                                  : render::sequential(values[i], range);
    }
    std::copy(c.begin(), c.end(), m_batch.rgba.begin() + static_cast<std::ptrdiff_t>(4 * i));
  }
  const int panel = panelWidth();
  m_renderer.render(m_batch, m_camera, viewWidth(), m_setup.height, m_style, static_cast<float>(m_setup.box.lx),
                    static_cast<float>(m_setup.box.ly), static_cast<float>(m_setup.top), panel);
  if (m_imgui) {
    m_panel.frequency = spectra.frequency;
    m_panel.powerVz = spectra.powerVz;
    m_panel.powerKe = spectra.powerKe;
    m_panel.peakVz = spectra.peakVz;
    m_panel.peakKe = spectra.peakKe;
    m_panel.overlay = {fmt::format("t = {:.2f} sqrt(d/g) = {:.4f} s (d = {:.0f} um)", time,
                                   time / m_panel.hertzPerUnit, m_setup.diameter * 1e6),
                       m_setup.facts.sceneLine, m_stiffnessLine,
                       spectra.peakVz > 0.0 ? fmt::format("peak f_v = {:.2f} sqrt(g/d) = {:.0f} Hz", spectra.peakVz,
                                                          spectra.peakVz * m_panel.hertzPerUnit)
                                            : std::string("spectrum: collecting samples")};
    m_panel.colourRange = render::isSigned(mode) ? range : 0.0;
    m_panel.colourLabel = label;
    m_imgui->frame(
        [&] {
          if (panel > 0) {
            ui::drawSpectrumPanel(ImVec2(0.0f, 0.0f), ImVec2(static_cast<float>(panel), static_cast<float>(m_setup.height)),
                                  m_panel);
          }
          if (hooks.build) hooks.build();
        },
        hooks.deltaSeconds, hooks.feed);
  }
  m_context.readPixels(m_pixels);
  return m_pixels;
}

std::pair<int, int> parseFrameSize(const std::string& text) {
  int width = 0, height = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &width, &height, &rest) != 2 || width < 160 || height < 120 || width % 2 || height % 2) {
    throw std::invalid_argument("--size must be WIDTHxHEIGHT, even and at least 160x120, e.g. 960x540, not '" + text + "'");
  }
  return {width, height};
}

}  // namespace booming::ui

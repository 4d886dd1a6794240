#include "ui/video_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/band_pass.hpp"
#include "analysis/spectrum.hpp"
#include "io/text_file.hpp"
#include "render/gl_context.hpp"
#include "scene/scene.hpp"

namespace booming::ui {

namespace fs = std::filesystem;

FolderFacts readFolderFacts(const fs::path& dir) {
  FolderFacts f;
  f.haveSeries = fs::exists(dir / "series.h5");
  if (f.haveSeries) {
    const io::SeriesColumn vz = io::readSeries(dir / "series.h5", "vz_bed");
    f.series.time = vz.time;
    f.series.vz = vz.value;
    f.series.ke = io::readSeries(dir / "series.h5", "ke_translational").value;
  }
  if (fs::exists(dir / "state.h5")) {
    const io::SavedState state = io::readState(dir / "state.h5");
    const scene::Scene s = scene::parseScene(state.scene, (dir / "state.h5").string());
    f.facts = factsOf(s, state.particles, state.box);
    f.kn = s.kn;
  }
  f.modeFrequency = io::readJsonNumber(dir / "analysis.json", "refined_frequency");
  if (!f.modeFrequency && f.series.time.size() >= 256 && f.facts.chain > 0.0) {
    const double peak = runningSpectra(f.series, f.series.time.size(), f.facts.chain).peakVz;
    if (peak > 0.0) f.modeFrequency = peak;
  }
  if (!f.modeFrequency) f.modeFrequency = io::readJsonNumber(dir / "summary.json", "chain_mode_frequency");
  return f;
}

FolderColouring::FolderColouring(const io::TrajectoryReader& trajectory, const ColouringOptions& o, const FolderFacts& folder, double frameDt)
    : m_trajectory(trajectory), m_options(o), m_mode(o.mode), m_n(trajectory.grains()),
      m_fixed(trajectory.fixed().begin(), trajectory.fixed().end()), m_values(m_n) {
  const std::size_t frames = trajectory.frames();
  if (frames * m_n * 6 * sizeof(float) <= kCacheBytes) {
    m_cache.resize(frames * m_n * 6);
    m_cached.assign(frames, 0);
  }
  readFrame(0);
  for (std::size_t i = 0; i < m_n; ++i) m_top = std::max(m_top, static_cast<double>(m_x[3 * i + 2]) + trajectory.radius()[i]);
  if (m_mode == render::ColourMode::ModeFilter) filterMode(folder, frameDt);
  envelope(folder.modeFrequency, frameDt);
}

void FolderColouring::readFrame(std::size_t k) {
  if (m_cache.empty() || !m_cached[k]) {
    m_trajectory.frame(k, m_x, m_v);
    if (m_cache.empty()) return;
    std::copy(m_x.begin(), m_x.end(), m_cache.begin() + static_cast<std::ptrdiff_t>(6 * k * m_n));
    std::copy(m_v.begin(), m_v.end(), m_cache.begin() + static_cast<std::ptrdiff_t>((6 * k + 3) * m_n));
    m_cached[k] = 1;
    return;
  }
  const auto from = m_cache.begin() + static_cast<std::ptrdiff_t>(6 * k * m_n);
  m_x.assign(from, from + static_cast<std::ptrdiff_t>(3 * m_n));
  m_v.assign(from + static_cast<std::ptrdiff_t>(3 * m_n), from + static_cast<std::ptrdiff_t>(6 * m_n));
}

void FolderColouring::load(std::size_t k) {
  readFrame(k);
  if (m_mode == render::ColourMode::ModeFilter) {
    std::copy(m_filtered.begin() + static_cast<std::ptrdiff_t>(k * m_n),
              m_filtered.begin() + static_cast<std::ptrdiff_t>((k + 1) * m_n), m_values.begin());
  } else {
    for (std::size_t i = 0; i < m_n; ++i) m_values[i] = valueOf(m_mode, i, m_x, m_v);
  }
}

double FolderColouring::range(std::size_t k) const {
  if (m_options.range) return *m_options.range;
  if (m_mode == render::ColourMode::Height) return m_top;
  const auto from = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, static_cast<std::ptrdiff_t>(k) - m_window));
  const auto to = std::min(m_percentile.size(), k + static_cast<std::size_t>(m_window) + 1);
  return *std::max_element(m_percentile.begin() + static_cast<std::ptrdiff_t>(from),
                           m_percentile.begin() + static_cast<std::ptrdiff_t>(to));
}

std::string FolderColouring::rangeRule() const {
  std::string rule = m_options.range ? "fixed (--range)"
                                     : fmt::format("envelope: {:.0f}th percentile of |value| per frame, maximised over +-{} frames",
                                                   100 * m_rangePercentile, m_window);
  if (m_mode == render::ColourMode::ModeFilter) {
    const auto [lo, hi] = std::minmax_element(m_centres.begin(), m_centres.end());
    rule += fmt::format("; values: vz band-passed (2nd order, forward-backward, zero phase) around the "
                        "mode tracked over +-4 periods ({:.4g} to {:.4g} sqrt(g/d)), bandwidth {:.2g} of it",
                        *lo, *hi, m_options.modeBand);
  }
  return rule;
}

// The mode filter's zero-phase band-pass needs every frame of every grain first (frames x grains floats). Its
// centre follows the mode as it drifts (a bed that stops rings lower while it compacts): the peak of vz_bed
// over +-4 periods of the run's mode around each frame, searched within a factor 1.6 of it, smoothed by a
// running median over 5 frames.
void FolderColouring::filterMode(const FolderFacts& folder, double frameDt) {
  const double f = *folder.modeFrequency;
  const Series& series = folder.series;
  const auto& times = m_trajectory.times();
  const std::size_t frames = m_trajectory.frames();
  m_centres = series.time.empty() ? std::vector<double>(frames, f)
                                  : analysis::peakTrack(series.vz, series.time, times, 4.0 / f, 4.0 / f, f / 1.6, 1.6 * f, f);
  std::vector<double> smooth(m_centres);
  for (std::size_t k = 0; k < frames; ++k) {
    std::vector<double> near(m_centres.begin() + static_cast<std::ptrdiff_t>(k >= 2 ? k - 2 : 0),
                             m_centres.begin() + static_cast<std::ptrdiff_t>(std::min(frames, k + 3)));
    std::nth_element(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(near.size() / 2), near.end());
    smooth[k] = near[near.size() / 2];
  }
  m_centres = smooth;
  m_filtered.resize(frames * m_n);
  for (std::size_t k = 0; k < frames; ++k) {
    readFrame(k);
    for (std::size_t i = 0; i < m_n; ++i) m_filtered[k * m_n + i] = m_v[3 * i + 2];
  }
  std::vector<analysis::BandPassDesign> designs;
  try {
    for (double c : m_centres) designs.push_back(analysis::designBandPass(c, m_options.modeBand * c, 1.0 / frameDt));
  } catch (const std::invalid_argument& e) {
    throw render::RenderError(
        fmt::format("the mode filter at {:.3f} sqrt(g/d): {} (lower output.frame_interval)", f, e.what()));
  }
  analysis::filterForwardBackward(designs, m_filtered, m_n);
}

// Colour range: a fixed --range, or an envelope that follows the bed's agitation: the 80th percentile of
// |value| per frame, maximised over a window of +-2 mode periods (so the in-phase flashing of the mode
// keeps its contrast while it decays, and a single frame near the turning point is not rescaled).
void FolderColouring::envelope(const std::optional<double>& modeFrequency, double frameDt) {
  const std::size_t frames = m_trajectory.frames();
  const double framesPerPeriod =
      modeFrequency && *modeFrequency > 0.0 && frameDt > 0.0 ? 1.0 / (*modeFrequency * frameDt) : 0.0;
  m_window = static_cast<std::ptrdiff_t>(std::ceil(2.0 * std::max(framesPerPeriod, 4.0)));
  m_percentile.assign(frames, 1.0);
  m_rangePercentile = m_mode == render::ColourMode::ModeFilter ? kModePercentile : kPercentile;
  if (m_options.range || m_mode == render::ColourMode::Height) return;
  std::vector<double> scratch;
  for (std::size_t k = 0; k < frames; ++k) {
    load(k);
    m_percentile[k] = percentileOf(m_values, m_fixed, scratch, m_rangePercentile);
  }
}

}  // namespace booming::ui

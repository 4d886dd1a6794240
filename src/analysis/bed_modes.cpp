#include "analysis/bed_modes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/spectrum.hpp"
#include "core/protocol.hpp"
#include "io/h5md.hpp"
#include "scene/scene.hpp"

namespace booming::analysis {

namespace fs = std::filesystem;

std::string BedModeReport::json() const {
  return fmt::format(
      "{{\n  \"from\": {},\n  \"samples\": {},\n  \"sample_interval\": {:.6g},\n  \"segment\": {},\n"
      "  \"resolution\": {:.6g},\n  \"layers\": {:.4f},\n  \"kn\": {},\n  \"chain_frequency\": {:.6g},\n"
      "  \"stop_time\": {},\n  \"peak_frequency\": {:.6g},\n  \"refined_frequency\": {:.6g},\n"
      "  \"peak_over_chain\": {:.4f},\n  \"peak_ratio\": {:.4g},\n"
      "  \"coherence_bottom_top\": {:.4f},\n  \"bottom_layer\": {},\n  \"top_layer\": {},\n"
      "  \"units\": \"frequencies in cycles per sqrt(d/g)\"\n}}\n",
      from, samples, sampleInterval, segment, resolution, layers, kn, chainFrequency, stopTime, peakFrequency,
      refinedFrequency, chainFrequency > 0 ? refinedFrequency / chainFrequency : 0.0, peakRatio, coherence, bottomLayer, topLayer);
}

BedModeReport analyseBed(const fs::path& dir, const AnalysisWindow& window) {
  if (!fs::exists(dir / "series.h5")) {
    throw std::runtime_error(dir.string() + " holds no series.h5: run a scene there first (booming run)");
  }
  const io::SavedState state = io::readState(dir / "state.h5");
  const scene::Scene scene = scene::parseScene(state.scene, (dir / "state.h5").string());
  BedModeReport r;
  r.kn = scene.kn;
  r.layers = core::layerCount(state.particles, state.box);
  r.chainFrequency = core::chainModeFrequency(r.kn, std::max(1.0, r.layers));

  const io::SeriesColumn vz = io::readSeries(dir / "series.h5", "vz_bed");
  const io::SeriesColumn vx = io::readSeries(dir / "series.h5", "vx_bed");
  const io::SeriesColumn layers = io::readSeries(dir / "series.h5", "vz_layers");
  for (std::size_t k = vx.value.size(); k-- > 0;) {
    if (std::abs(vx.value[k]) >= 1e-2) {
      if (k + 1 < vx.value.size()) r.stopTime = vx.time[k + 1];
      break;
    }
    if (k == 0) r.stopTime = vx.time[0];
  }
  double from = window.from;
  if (window.afterStop) {
    if (r.stopTime < 0.0) {
      throw std::runtime_error((dir / "series.h5").string() +
                               ": the flow never stopped (|vx_bed| >= 1e-2 at the end): analyse with --from instead");
    }
    from = r.stopTime + *window.afterStop;
  }
  std::size_t first = 0;
  while (first < vz.time.size() && vz.time[first] < from) ++first;
  std::size_t end = vz.time.size();
  if (window.length) {
    end = first;
    while (end < vz.time.size() && vz.time[end] < from + *window.length) ++end;
  }
  r.from = first < vz.time.size() ? vz.time[first] : from;
  r.samples = end - first;
  if (r.samples < 64) {
    throw std::runtime_error(fmt::format("{}: {} samples after t = {}: too few for a spectrum (64 at least)",
                                         (dir / "series.h5").string(), r.samples, from));
  }
  r.sampleInterval = (vz.time[end - 1] - vz.time[first]) / static_cast<double>(r.samples - 1);
  const std::vector<double> x(vz.value.begin() + static_cast<std::ptrdiff_t>(first),
                              vz.value.begin() + static_cast<std::ptrdiff_t>(end));
  r.segment = segmentLengthFor(r.samples);
  const Spectrum s = welch(x, r.sampleInterval, r.segment);
  r.resolution = s.resolution;
  const Peak peak = findPeak(s, 0.1 * r.chainFrequency, 3.0 * r.chainFrequency);
  r.peakFrequency = peak.frequency;
  r.peakRatio = peak.ratio;
  r.refinedFrequency = refinedPeakFrequency(x, r.sampleInterval, std::max(0.1 * r.chainFrequency, peak.frequency - s.resolution),
                                            std::min(3.0 * r.chainFrequency, peak.frequency + s.resolution));

  // Bottom and top layers: inside the lowest and highest bins that hold mobile grains in every analysed
  // sample (those two are the sparse base holes and the surface, averaged over few grains).
  const std::size_t bins = layers.columns;
  std::vector<std::size_t> filled(bins, 0);
  for (std::size_t t = first; t < end; ++t) {
    for (std::size_t b = 0; b < bins; ++b) filled[b] += layers.value[t * bins + b] != 0.0 ? 1 : 0;
  }
  std::vector<std::size_t> full;
  for (std::size_t b = 0; b < bins; ++b) {
    if (filled[b] >= r.samples) full.push_back(b);
  }
  if (full.size() < 4) throw std::runtime_error("the bed has fewer than four layers that stay filled");
  r.bottomLayer = full.front() + 1;
  r.topLayer = full.back() - 1;
  std::vector<double> bottom(r.samples), top(r.samples);
  for (std::size_t t = 0; t < r.samples; ++t) {
    bottom[t] = layers.value[(first + t) * bins + r.bottomLayer];
    top[t] = layers.value[(first + t) * bins + r.topLayer];
  }
  r.coherence = coherence(bottom, top, r.sampleInterval, r.segment)[peak.index];
  return r;
}

}  // namespace booming::analysis

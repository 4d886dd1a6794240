#include "analysis/bed_modes.hpp"

#include <numbers>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <tuple>

#include "analysis/spectrum.hpp"
#include "core/protocol.hpp"
#include "io/h5md.hpp"
#include "io/json.hpp"
#include "scene/scene.hpp"

namespace booming::analysis {

namespace fs = std::filesystem;

std::string BedModeReport::json() const {
  using io::fixed, io::significant;
  io::Json j;
  j["from"] = io::number(from);
  j["samples"] = samples;
  j["sample_interval"] = significant(sampleInterval, 6);
  j["segment"] = segment;
  j["resolution"] = significant(resolution, 6);
  j["layers"] = fixed(layers, 4);
  j["kn"] = io::number(kn);
  j["chain_frequency"] = significant(chainFrequency, 6);
  j["stop_time"] = io::number(stopTime);
  j["peak_frequency"] = significant(peakFrequency, 6);
  j["refined_frequency"] = significant(refinedFrequency, 6);
  j["peak_over_chain"] = fixed(chainFrequency > 0 ? refinedFrequency / chainFrequency : 0.0, 4);
  j["peak_ratio"] = significant(peakRatio, 4);
  j["coherence_bottom_top"] = fixed(coherence, 4);
  j["bottom_layer"] = bottomLayer;
  j["top_layer"] = topLayer;
  if (!detection.empty()) {
    j["window_rule"] = windowRule;
    j["mode_detected"] = detected;
    j["detection"] = detection;
  }
  j["frequency_uncertainty"] = significant(frequencyUncertainty, 3);
  j["amplitude"] = significant(amplitude, 6);
  j["band_rms"] = significant(bandRms, 6);
  j["amplitude_used"] = "amplitude (least-squares sinusoid of vz_bed at refined_frequency), sqrt(g d)";
  j["ke_frequency"] = significant(keFrequency, 6);
  j["ke_frequency_uncertainty"] = significant(keFrequencyUncertainty, 3);
  j["ke_amplitude"] = significant(keAmplitude, 6);
  j["ke_over_vz_frequency"] = fixed(keOverVz, 4);
  j["ke_prominence_at_f_v"] = significant(keProminenceAtFv, 4);
  j["ke_prominence_at_2f_v"] = significant(keProminenceAt2Fv, 4);
  j["base_height"] = significant(baseHeight, 4);
  j["surface_height"] = significant(surfaceHeight, 4);
  j["mode_shape_deviation"] = significant(modeShapeDeviation, 4);
  io::Json shape = io::Json::array();
  for (const Layer& l : modeShape) {
    shape.push_back({{"z", significant(l.z, 4)},
                     {"amplitude", significant(l.amplitude, 4)},
                     {"phase_deg", significant(l.phase, 4)},
                     {"coherence", significant(l.coherence, 4)},
                     {"quarter_wave", significant(l.quarterWave, 4)}});
  }
  j["mode_shape"] = std::move(shape);
  const StressBalance& b = stressBalance;
  j["stress_balance"] = nullptr;
  if (b.measured) {
    j["stress_balance"] = {{"theta_deg", significant(b.theta, 6)},
                           {"tan_theta", fixed(b.tanTheta(), 5)},
                           {"bulk_from", significant(b.from, 3)},
                           {"bulk_to", significant(b.to, 3)},
                           {"bins", b.bins},
                           {"friction", fixed(b.friction, 5)},
                           {"friction_spread", fixed(b.frictionSpread, 5)},
                           {"friction_slope", fixed(b.frictionSlope, 5)},
                           {"stress_zz_over_overburden", fixed(b.weightRatio, 5)},
                           {"weight_spread", fixed(b.weightSpread, 5)},
                           {"meaning", "friction = -stress_xz / stress_zz over the bulk's bins (tan theta in a steady "
                                       "uniform flow); stresses in m g / d^2, compressive positive"}};
  }
  io::Json profile = io::Json::array();
  for (const Profile& l : profiles) {
    profile.push_back({{"z", significant(l.z, 4)},
                       {"vx", significant(l.vx, 5)},
                       {"phi", significant(l.phi, 4)},
                       {"temperature", significant(l.temperature, 5)},
                       {"stress_xx", significant(l.stressXx, 5)},
                       {"stress_yy", significant(l.stressYy, 5)},
                       {"stress_zz", significant(l.stressZz, 5)},
                       {"stress_xz", significant(l.stressXz, 5)},
                       {"overburden", significant(l.overburden, 5)}});
  }
  j["profiles"] = std::move(profile);
  j["units"] = "frequencies in cycles per sqrt(d/g), velocities sqrt(g d), energies m g d per grain, heights d";
  return io::jsonText(j);
}

namespace {

// The bulk's steady-flow balance from the stress profiles (bins from 2 d above the base to 3 d below the surface).
void addStressBalance(double theta, BedModeReport& r) {
  BedModeReport::StressBalance& s = r.stressBalance;
  s.theta = theta;
  s.from = r.baseHeight + 2.0;
  s.to = r.surfaceHeight - 3.0;
  std::vector<double> friction, weight, zz, xz;
  for (const auto& l : r.profiles) {
    if (l.z < s.from || l.z > s.to || !(l.stressZz > 0.0) || !(l.overburden > 0.0)) continue;
    friction.push_back(-l.stressXz / l.stressZz);
    weight.push_back(l.stressZz / l.overburden);
    zz.push_back(l.stressZz);
    xz.push_back(-l.stressXz);
  }
  s.bins = friction.size();
  if (s.bins < 3) return;
  const auto meanAndSpread = [](const std::vector<double>& v) {
    double m = 0.0, q = 0.0;
    for (double x : v) m += x / static_cast<double>(v.size());
    for (double x : v) q += (x - m) * (x - m) / static_cast<double>(v.size() - 1);
    return std::make_pair(m, std::sqrt(q));
  };
  std::tie(s.friction, s.frictionSpread) = meanAndSpread(friction);
  std::tie(s.weightRatio, s.weightSpread) = meanAndSpread(weight);
  const auto [mz, spreadZ] = meanAndSpread(zz);
  const auto [mx, spreadX] = meanAndSpread(xz);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t k = 0; k < zz.size(); ++k) {
    sxy += (zz[k] - mz) * (xz[k] - mx);
    sxx += (zz[k] - mz) * (zz[k] - mz);
  }
  s.frictionSlope = sxx > 0.0 ? sxy / sxx : NAN;
  s.measured = true;
}

// The stress profiles (averaged over samples [first, end)), each bin's overburden from the solid fraction
// above it, and the bulk's steady-flow balance. Series written before the stress existed leave them NaN.
void addStressProfiles(const io::RunRecord& run, double theta, std::size_t first, std::size_t end, double width,
                       BedModeReport& r) {
  if (r.profiles.empty()) return;
  std::vector<io::SeriesColumn> stress;
  try {
    for (const char* name : {"stress_xx_layers", "stress_yy_layers", "stress_zz_layers", "stress_xz_layers"}) {
      stress.push_back(run.column(name));
    }
  } catch (const std::exception&) {
    return;  // an older series.h5
  }
  const std::size_t bins = stress[0].columns;
  for (std::size_t b = 0; b < r.profiles.size() && b < bins; ++b) {
    double* out[] = {&r.profiles[b].stressXx, &r.profiles[b].stressYy, &r.profiles[b].stressZz, &r.profiles[b].stressXz};
    for (std::size_t c = 0; c < 4; ++c) {
      double sum = 0.0, count = 0.0;
      for (std::size_t k = first; k < end && k * bins + b < stress[c].value.size(); ++k) {
        const double v = stress[c].value[k * bins + b];
        if (!std::isfinite(v)) continue;  // a resumed older series' padding
        sum += v;
        count += 1.0;
      }
      *out[c] = count > 0.0 ? sum / count : NAN;
    }
  }
  // The grains' density (mass over volume, all grains) turns the solid fraction into mass per volume.
  const core::Particles& grains = run.state.particles;
  double mass = 0.0, volume = 0.0;
  for (std::size_t i = 0; i < grains.size(); ++i) {
    mass += grains.mass[i];
    volume += 4.0 / 3.0 * std::numbers::pi * std::pow(grains.radius[i], 3.0);
  }
  const double density = volume > 0.0 ? mass / volume : 0.0;
  const double cosTheta = std::cos(theta * std::numbers::pi / 180.0);
  // The profiles stop 1 d above the surface: what lies above them is negligible.
  double above = 0.0;
  for (std::size_t b = r.profiles.size(); b-- > 0;) {
    const double layer = density * r.profiles[b].phi * width * cosTheta;
    r.profiles[b].overburden = above + 0.5 * layer;
    above += layer;
  }
  addStressBalance(theta, r);
}

// When |vx_bed| fell below 1e-2 sqrt(gd) for good (-1: it never did).
double stopTimeOf(const io::SeriesColumn& vx) {
  for (std::size_t k = vx.value.size(); k-- > 0;) {
    if (std::abs(vx.value[k]) >= 1e-2) return k + 1 < vx.value.size() ? vx.time[k + 1] : -1.0;
    if (k == 0) return vx.time[0];
  }
  return -1.0;
}

// The analysed samples [first, end) of `window`; sets the report's window (from, samples, sampleInterval).
std::pair<std::size_t, std::size_t> selectWindow(const io::SeriesColumn& vz, const AnalysisWindow& window,
                                                 const std::string& series, BedModeReport& r) {
  double from = window.from;
  if (window.afterStop) {
    if (r.stopTime < 0.0) {
      throw std::runtime_error(series + ": the flow never stopped (|vx_bed| >= 1e-2 at the end): analyse with --from instead");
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
    throw std::runtime_error(
        fmt::format("{}: {} samples after t = {}: too few for a spectrum (64 at least)", series, r.samples, from));
  }
  r.sampleInterval = (vz.time[end - 1] - vz.time[first]) / static_cast<double>(r.samples - 1);
  return {first, end};
}

// The peak of vz_bed (the window's samples x) between 0.1 and 3 times the chain model: its Welch bin and the
// refined frequency.
Peak vzPeak(const std::vector<double>& x, BedModeReport& r) {
  r.segment = segmentLengthFor(r.samples);
  r.vzSpectrum = welch(x, r.sampleInterval, r.segment);
  const Spectrum& s = r.vzSpectrum;
  r.resolution = s.resolution;
  const Peak peak = findPeak(s, 0.1 * r.chainFrequency, 3.0 * r.chainFrequency);
  r.peakFrequency = peak.frequency;
  r.peakRatio = peak.ratio;
  r.refinedFrequency = refinedPeakFrequency(x, r.sampleInterval, std::max(0.1 * r.chainFrequency, peak.frequency - s.resolution),
                                            std::min(3.0 * r.chainFrequency, peak.frequency + s.resolution));
  r.vz = x;
  return peak;
}

// The peak's uncertainty and the oscillation's size; the spectrogram for the plots.
void oscillationSize(BedModeReport& r) {
  const std::vector<double>& x = r.vz;
  const double fmin = std::max(0.1 * r.chainFrequency, r.peakFrequency - r.resolution);
  const double fmax = std::min(3.0 * r.chainFrequency, r.peakFrequency + r.resolution);
  r.frequencyUncertainty = estimatePeak(x, r.sampleInterval, fmin, fmax).uncertainty;
  r.amplitude = fitSinusoid(x, r.sampleInterval, r.refinedFrequency).amplitude;
  r.bandRms = analysis::bandRms(r.vzSpectrum, 0.8 * r.refinedFrequency, 1.2 * r.refinedFrequency);
  r.vzSpectrogram = spectrogram(x, r.sampleInterval, r.segment, std::max<std::size_t>(1, r.segment / 4));
}

// One layer's vz over the window.
std::vector<double> layerSeries(const io::SeriesColumn& layers, std::size_t first, std::size_t samples, std::size_t b) {
  std::vector<double> v(samples);
  for (std::size_t t = 0; t < samples; ++t) v[t] = layers.value[(first + t) * layers.columns + b];
  return v;
}

// Bottom and top layers: inside the lowest and highest bins that hold mobile grains in every analysed
// sample (those two are the sparse base holes and the surface, averaged over few grains); their coherence.
void bottomTopCoherence(const io::SeriesColumn& layers, std::size_t first, std::size_t end, const Peak& peak,
                        BedModeReport& r) {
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
  r.coherenceSpectrum = coherence(layerSeries(layers, first, r.samples, r.bottomLayer),
                                  layerSeries(layers, first, r.samples, r.topLayer), r.sampleInterval, r.segment);
  r.coherence = r.coherenceSpectrum[peak.index];
}

// The kinetic energy oscillates at 2 f_v about rest (KE ~ v^2) and at f_v when a mean motion V beats with
// the vibration (KE ~ V v): its peak is sought near both, and the more prominent one (over its
// background) is taken; both prominences are reported.
void kineticEnergyPeak(const io::SeriesColumn& ke, std::size_t first, std::size_t end, BedModeReport& r) {
  r.ke.assign(ke.value.begin() + static_cast<std::ptrdiff_t>(first), ke.value.begin() + static_cast<std::ptrdiff_t>(end));
  r.keSpectrum = welch(r.ke, r.sampleInterval, r.segment);
  // (Each window at least a bin either side, for short records.)
  const double resolution = r.resolution;
  const auto near = [&](double centre, double half) {
    return findPeak(r.keSpectrum, std::min(centre - half, centre - resolution), std::max(centre + half, centre + resolution));
  };
  const Peak keNearFv = near(r.refinedFrequency, 0.2 * r.refinedFrequency);
  const Peak keNear2Fv = near(2.0 * r.refinedFrequency, 0.3 * r.refinedFrequency);
  r.keProminenceAtFv = keNearFv.ratio;
  r.keProminenceAt2Fv = keNear2Fv.ratio;
  const Peak kePeak = keNear2Fv.ratio > keNearFv.ratio ? keNear2Fv : keNearFv;
  const PeakEstimate keEstimate =
      estimatePeak(r.ke, r.sampleInterval, kePeak.frequency - resolution, kePeak.frequency + resolution);
  r.keFrequency = keEstimate.frequency;
  r.keFrequencyUncertainty = keEstimate.uncertainty;
  r.keAmplitude = fitSinusoid(r.ke, r.sampleInterval, r.keFrequency).amplitude;
  r.keOverVz = r.keFrequency / r.refinedFrequency;
}

// The top of the fixed base (the highest fixed grain's top) and the surface (99th percentile of the mobile
// grains' tops).
void bedHeights(const core::Particles& p, BedModeReport& r) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i]) r.baseHeight = std::max(r.baseHeight, p.z[i] + p.radius[i]);
  }
  std::vector<double> tops;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.fixed[i]) tops.push_back(p.z[i] + p.radius[i]);
  }
  if (!tops.empty()) {
    const auto k99 = static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(tops.size() - 1));
    std::nth_element(tops.begin(), tops.begin() + k99, tops.end());
    r.surfaceHeight = tops[static_cast<std::size_t>(k99)];
  }
}

// The mode shape against the top layer, and the quarter wave between the base and the surface.
void modeShape(const io::SeriesColumn& layers, std::size_t first, const Peak& peak, double width, BedModeReport& r) {
  const std::vector<double> top = layerSeries(layers, first, r.samples, r.topLayer);
  double deviation = 0.0;
  for (std::size_t b = r.bottomLayer; b <= r.topLayer; ++b) {
    const CrossSpectrum c = crossSpectrum(layerSeries(layers, first, r.samples, b), top, r.sampleInterval, r.segment);
    const std::complex<double> h = c.xy[peak.index] / c.yy[peak.index];
    BedModeReport::Layer l;
    l.z = (static_cast<double>(b) + 0.5) * width;
    l.amplitude = std::abs(h);
    l.phase = std::arg(h) * 180.0 / std::numbers::pi;
    l.coherence = c.coherence(peak.index);
    const double height = r.surfaceHeight - r.baseHeight;
    l.quarterWave = height > 0.0 ? std::sin(0.5 * std::numbers::pi * std::clamp((l.z - r.baseHeight) / height, 0.0, 1.0)) /
                                       std::sin(0.5 * std::numbers::pi * std::clamp(((static_cast<double>(r.topLayer) + 0.5) * width - r.baseHeight) / height, 1e-6, 1.0))
                                 : 0.0;
    deviation += (l.amplitude - l.quarterWave) * (l.amplitude - l.quarterWave);
    r.modeShape.push_back(l);
  }
  r.modeShapeDeviation = r.modeShape.empty() ? 0.0 : std::sqrt(deviation / static_cast<double>(r.modeShape.size()));
}

// Depth profiles, averaged over the window (series written before they existed have none).
void depthProfiles(const io::RunRecord& run, std::size_t first, std::size_t end, double width, BedModeReport& r) {
  try {
    const io::SeriesColumn& vxl = run.column("vx_layers");
    const io::SeriesColumn& phi = run.column("phi_layers");
    const io::SeriesColumn& temperature = run.column("temperature_layers");
    const std::size_t profileBins = phi.columns;
    for (std::size_t b = 0; b < profileBins && (static_cast<double>(b) + 0.5) * width <= r.surfaceHeight + 1.0; ++b) {
      BedModeReport::Profile l;
      l.z = (static_cast<double>(b) + 0.5) * width;
      double count = 0.0;
      for (std::size_t k = first; k < end && k * profileBins + b < phi.value.size(); ++k) {
        l.vx += vxl.value[k * profileBins + b];
        l.phi += phi.value[k * profileBins + b];
        l.temperature += temperature.value[k * profileBins + b];
        count += 1.0;
      }
      if (count == 0.0 || std::isnan(l.phi)) break;
      l.vx /= count;
      l.phi /= count;
      l.temperature /= count;
      r.profiles.push_back(l);
    }
  } catch (const std::exception&) {
    r.profiles.clear();  // an older series.h5
  }
}

}  // namespace

BedModeReport analyseBed(const io::RunRecord& run, const AnalysisWindow& window) {
  const io::SavedState& state = run.state;
  const scene::Scene scene = scene::parseScene(state.scene, (run.dir / "state.h5").string());
  BedModeReport r;
  r.kn = scene.kn;
  r.layers = core::layerCount(state.particles, state.box);
  r.chainFrequency = core::chainModeFrequency(scene.contact(), std::max(1.0, r.layers));

  const io::SeriesColumn& vz = run.column("vz_bed");
  const io::SeriesColumn& vx = run.column("vx_bed");
  const io::SeriesColumn& layers = run.column("vz_layers");
  r.stopTime = stopTimeOf(vx);
  const auto [first, end] = selectWindow(vz, window, (run.dir / "series.h5").string(), r);
  r.time.assign(vz.time.begin() + static_cast<std::ptrdiff_t>(first), vz.time.begin() + static_cast<std::ptrdiff_t>(end));
  const Peak peak = vzPeak(std::vector<double>(vz.value.begin() + static_cast<std::ptrdiff_t>(first),
                                               vz.value.begin() + static_cast<std::ptrdiff_t>(end)),
                           r);
  bottomTopCoherence(layers, first, end, peak, r);
  oscillationSize(r);
  kineticEnergyPeak(run.column("ke_translational"), first, end, r);
  bedHeights(state.particles, r);
  modeShape(layers, first, peak, scene.layerWidth, r);
  depthProfiles(run, first, end, scene.layerWidth, r);
  addStressProfiles(run, scene.finalTheta(), first, end, scene.layerWidth, r);
  return r;
}

BedModeReport analyseBed(const fs::path& dir, const AnalysisWindow& window) { return analyseBed(io::loadRun(dir), window); }

}  // namespace booming::analysis

#include "sound/clips.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "analysis/hertz.hpp"
#include "analysis/spectrum.hpp"
#include "core/protocol.hpp"
#include "io/h5md.hpp"
#include "scene/scene.hpp"
#include "study/ringing.hpp"

namespace booming::sound {

Clip makeClip(const ClipOptions& o, const PhysicalScale& scale) {
  return o.mode == "audify" ? audifyClip(o, scale) : o.mode == "synth" ? synthClip(o, scale) : extrapolateClip(o, scale);
}

// The record where the bed rings (or as told), played at the physical scale.
Clip audifyClip(const ClipOptions& o, const PhysicalScale& scale) {
  const analysis::BedModeReport r = study::analyseWhereItRings(o.dir, o.window);
  if (r.time.size() < 2) throw SoundError("audify: the window holds too few samples");
  const io::SeriesColumn series = io::readSeries(o.dir / "series.h5", o.observable);
  const double t0 = r.time.front() - 0.5 * r.sampleInterval, t1 = r.time.back() + 0.5 * r.sampleInterval;
  std::vector<double> values;
  for (std::size_t i = 0; i < series.time.size(); ++i) {
    if (series.time[i] >= t0 && series.time[i] <= t1) values.push_back(series.value[i]);
  }
  if (values.size() < 64) throw SoundError("too few samples in the window to audify (64 at least)");
  // The kinetic energy of a vibration about rest swings at twice the velocity's frequency.
  const bool energy = o.observable == "ke_translational";
  const double simulatedTone = energy ? r.keFrequency : r.refinedFrequency;
  AudifyOptions options;
  options.tone = scale.hertz(simulatedTone);
  options.loudness = o.loudness;
  const AudifyResult a = audify(values, r.sampleInterval, scale, o.duration, options);
  Clip clip;
  clip.samples = a.samples;
  clip.tone = options.tone;
  clip.loudness = a.loudness;
  const std::string extension =
      a.grainSeconds > 0.0
          ? fmt::format("stretched {:.3g} times (WSOLA, as the video's soundtrack): Hann grains of {:.3g} ms (4 periods of "
                        "the tone) every half grain, each read near where an even sweep through the record has reached "
                        "(up to two grains off, so its noise does not repeat at the grain rate), at the offset within "
                        "0.6 periods that best continues the last one; no loop, so no seam repeats",
                        a.stretch, 1e3 * a.grainSeconds)
          : "none: the record is at least as long as the clip, which plays its start";
  using io::significant;
  io::Json& d = clip.details;
  d["hypothesis"] = "none: the simulated bed itself, heard at the physical scale of d";
  d["observable"] = o.observable;
  d["window"] = {{"from", significant(r.time.front(), 6)},
                 {"to", significant(r.time.back(), 6)},
                 {"samples", values.size()},
                 {"rule", r.windowRule}};
  d["tone_from"] = fmt::format("the window's {} at {:.6g} sqrt(g/d){}",
                               energy ? "kinetic energy's peak" : "mean vertical velocity's peak", simulatedTone,
                               energy ? " (twice the mode for a vibration about rest)" : "");
  d["mode_detected"] = r.detected;
  d["detection"] = r.detection;
  d["record_seconds"] = significant(a.recordSeconds, 6);
  d["source_rate_hz"] = a.sourceRate;
  d["high_pass"] = {{"cutoff_hz", significant(a.highPassHz, 6)},
                    {"of_tone", significant(options.highPass, 4)},
                    {"filter", "fourth-order Butterworth run forward and backward (zero phase): gain 1 / (1 + (fc / "
                               "f)^8), -6 dB at the cutoff, -80 dB a decade below it"}};
  d["detrend"] = "linear, over the window (a stopping flow is not a sound)";
  d["extension"] = extension;
  d["stretch"] = significant(a.stretch, 6);
  d["grain_seconds"] = significant(a.grainSeconds, 6);
  d["fade_seconds"] = {significant(options.fadeIn, 6), significant(options.fadeOut, 6)};
  return clip;
}

// The record's spectral peaks (Welch, vz_bed): the main one and up to two more local maxima within
// [0.1, 3] x the chain model holding at least a tenth of its power, each with its amplitude (sqrt of the
// power) and half-power width.
Clip synthClip(const ClipOptions& o, const PhysicalScale& scale) {
  Clip clip;
  const io::RunRecord run = io::loadRun(o.dir);
  const analysis::BedModeReport mode = study::analyseWhereItRings(run, o.window);
  const io::SeriesColumn& vz = run.column("vz_bed");
  std::vector<double> window;  // vz_bed over the window where the bed rings (as audify and analyse take it)
  const double t0 = mode.from - 0.5 * mode.sampleInterval;
  const double t1 = mode.from + (static_cast<double>(mode.samples) - 0.5) * mode.sampleInterval;
  for (std::size_t i = 0; i < vz.time.size(); ++i) {
    if (vz.time[i] >= t0 && vz.time[i] <= t1) window.push_back(vz.value[i]);
  }
  if (window.size() < 64) throw SoundError("synth: too few samples in the window (64 at least)");
  const analysis::Spectrum s = analysis::welch(window, mode.sampleInterval, analysis::segmentLengthFor(window.size()));
  std::vector<std::size_t> maxima;
  for (std::size_t k = 1; k + 1 < s.power.size(); ++k) {
    const double f = s.frequency[k];
    if (f < 0.1 * mode.chainFrequency || f > 3.0 * mode.chainFrequency) continue;
    if (s.power[k] > s.power[k - 1] && s.power[k] >= s.power[k + 1]) maxima.push_back(k);
  }
  std::sort(maxima.begin(), maxima.end(), [&](std::size_t a, std::size_t b) { return s.power[a] > s.power[b]; });
  std::vector<Partial> partials;
  io::Json list = io::Json::array();
  for (std::size_t m = 0; m < maxima.size() && partials.size() < 3; ++m) {
    const std::size_t k = maxima[m];
    if (s.power[k] < 0.1 * s.power[maxima[0]]) break;
    std::size_t lo = k, hi = k;
    while (lo > 0 && s.power[lo] > 0.5 * s.power[k]) --lo;
    while (hi + 1 < s.power.size() && s.power[hi] > 0.5 * s.power[k]) ++hi;
    const double width = 0.5 * (s.frequency[hi] - s.frequency[lo]);
    const double f = m == 0 ? mode.refinedFrequency : s.frequency[k];
    partials.push_back({scale.hertz(f), std::sqrt(s.power[k] / s.power[maxima[0]]), scale.hertz(width)});
    list.push_back({{"hz", io::significant(partials.back().frequency, 6)},
                    {"amplitude", io::significant(partials.back().amplitude, 4)},
                    {"width_hz", io::significant(partials.back().width, 4)}});
  }
  if (partials.empty()) partials.push_back({scale.hertz(mode.refinedFrequency), 1.0, 0.0});
  clip.samples = synthesise(partials, o.duration);
  clip.tone = partials.front().frequency;
  clip.details["hypothesis"] = "none: the simulated bed's spectral peaks, resynthesised at the physical scale of d";
  clip.details["partials"] = std::move(list);
  clip.details["partials_hz"] = {io::significant(partials.front().frequency, 6)};
  clip.details["from_frequency"] = io::significant(mode.refinedFrequency, 6);
  clip.details["window"] = {{"from", io::significant(mode.from, 6)},
                            {"to", io::significant(mode.from + mode.sampleInterval * static_cast<double>(mode.samples), 6)},
                            {"rule", mode.windowRule}};
  clip.details["mode_detected"] = mode.detected;
  return clip;
}

// The paper's argument: the measured frequency carried by the chain model of the run's own contact law
// (f ~ sqrt(kn) / nL for linear springs, kn^{1/3} nL^{-5/6} for Hertz) to a real bed's depth and to a
// stiffness (for linear springs the paper's Hertz estimate for glass at this diameter and depth; for the
// Hertz and soft-layer laws glass itself at this diameter), softened by a factor.
Clip extrapolateClip(const ClipOptions& o, const PhysicalScale& scale) {
  Clip clip;
  const io::RunRecord run = io::loadRun(o.dir);
  const analysis::BedModeReport mode = study::analyseWhereItRings(run, o.window);
  const scene::Scene simulated = scene::parseScene(run.state.scene, (o.dir / "state.h5").string());
  const bool linear = simulated.law == core::NormalLaw::Hooke;
  analysis::Material glass;
  const double k = analysis::hertzK(glass, o.contact == "sphere-sphere" ? analysis::HertzContact::SphereSphere
                                                                      : analysis::HertzContact::Paper);
  double knTarget = mode.kn;
  std::string hypothesis;
  if (o.stiffness == "hertz") {
    knTarget = (linear ? analysis::hertzStiffness(k, o.layers, o.diameter)
                       : core::hertzStiffnessOf(core::materialPreset("glass"), o.diameter, o.gravity)) /
               o.softer;
    const std::string what = linear ? fmt::format("Hertz contacts of glass linearised at this depth ({} prefactor): kn d/mg = {:.3g}", o.contact, knTarget)
                                    : fmt::format("{} contacts of glass (E = 50 GPa, nu = 0.2, rho = 2400): Hertz kn = {:.3g}", scene::toString(simulated.law), knTarget);
    hypothesis = o.softer == 1.0 ? what : fmt::format("{:g} times softer than {}", o.softer, what);
  } else if (o.stiffness == "simulated") {
    knTarget = mode.kn / o.softer;
    hypothesis = fmt::format("the simulated stiffness kn = {:.3g}", knTarget);
  } else {
    knTarget = std::stod(o.stiffness) / o.softer;
    hypothesis = fmt::format("a given stiffness kn = {:.3g}", knTarget);
  }
  double target = 0.0;
  std::string law;
  if (linear) {
    target = analysis::extrapolateFrequency(mode.refinedFrequency, mode.kn, mode.layers, knTarget, o.layers);
    law = "f_target = f sqrt(kn_target / kn) nL / nL_target";
  } else {
    core::ContactParams from = simulated.contact();
    core::ContactParams to = simulated.contactAt(knTarget);
    target = mode.refinedFrequency * core::chainModeFrequency(to, o.layers) /
             core::chainModeFrequency(from, std::max(1.0, mode.layers));
    law = fmt::format("f_target = f chain(kn_target, nL_target) / chain(kn, nL), the chain model of the {} law "
                      "(contact j carries j mg; {:.4g} / {:.4g})",
                      scene::toString(simulated.law), core::chainModeFrequency(to, o.layers), core::chainModeFrequency(from, std::max(1.0, mode.layers)));
  }
  clip.samples = synthesise({{scale.hertz(target), 1.0}}, o.duration);
  clip.tone = scale.hertz(target);
  using io::significant;
  io::Json& d = clip.details;
  d["hypothesis"] = fmt::format("{} at nL = {:g} layers, d = {:g} m", hypothesis, o.layers, o.diameter);
  d["measured_frequency"] = significant(mode.refinedFrequency, 6);
  d["window"] = {{"from", significant(mode.from, 6)},
                 {"to", significant(mode.from + mode.sampleInterval * static_cast<double>(mode.samples), 6)},
                 {"rule", mode.windowRule}};
  d["mode_detected"] = mode.detected;
  d["measured_law"] = scene::toString(simulated.law);
  d["measured_kn"] = significant(mode.kn, 6);
  d["measured_layers"] = significant(mode.layers, 4);
  d["target_kn"] = significant(knTarget, 6);
  d["target_layers"] = significant(o.layers, 6);
  d["hertz_K"] = significant(k, 6);
  d["hertz_overlap_m"] = significant(analysis::hertzOverlap(k, o.layers, o.diameter), 4);
  d["target_frequency"] = significant(target, 6);
  d["partials_hz"] = {significant(scale.hertz(target), 6)};
  d["law"] = law;
  fmt::print("extrapolated: {} at nL = {:g}: {:.3f} sqrt(g/d) = {:.1f} Hz (measured {:.3f} at kn = {:g}, nL = {:.2f})\n",
             hypothesis, o.layers, target, scale.hertz(target), mode.refinedFrequency, mode.kn, mode.layers);
  return clip;
}

ToneShares toneShares(const std::vector<float>& samples, double tone) {
  ToneShares s;
  s.tone = tone;
  std::size_t n = 8;
  while (n < 16384 && 2 * n <= samples.size()) n *= 2;
  if (samples.size() < n) return s;
  const std::vector<double> x(samples.begin(), samples.end());
  const analysis::Spectrum spectrum = analysis::welch(x, 1.0 / kSampleRate, n, analysis::Detrend::None);
  s.nearTone = analysis::powerShare(spectrum, tone / kNear, tone * kNear);
  s.below100 = analysis::powerShare(spectrum, 0.0, 100.0);
  return s;
}

}  // namespace booming::sound

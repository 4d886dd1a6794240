// booming sonify: a run's bed heard at the physical scale of a grain diameter, as a WAV or FLAC clip with a
// JSON sidecar and, with the renderer built, the clip's spectrogram as a PNG beside it:
//   audify       the record itself where the bed rings (the window rule of `booming analyse`, or --from,
//                --after-stop, --length), high-passed, stretched without a loop, faded (sound/sonify.hpp)
//   synth        a tone from the record's spectral peaks
//   extrapolate  the measured tone carried by the paper's scaling laws to a real bed's depth and stiffness
// Every clip is normalised to the same loudness (BS.1770 integrated, EBU R128's -23 LUFS by default), and its
// sidecar states the share of its power near its tone (within a factor 1.4) and below 100 Hz.

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "analysis/hertz.hpp"
#include "analysis/spectrum.hpp"
#include "app/analysis_outputs.hpp"
#include "app/commands/commands.hpp"
#include "core/protocol.hpp"
#include "io/h5md.hpp"
#include "io/json.hpp"
#include "io/text_file.hpp"
#include "scene/scene.hpp"
#include "sound/dsp.hpp"
#include "sound/sonify.hpp"

#ifdef BOOMING_WITH_RENDER
#include "render/colormap.hpp"
#include "ui/figure.hpp"
#include "ui/palette.hpp"
#include "ui/plot.hpp"
#endif

namespace booming::app::commands {

namespace fs = std::filesystem;

namespace {

struct SonifyOptions {
  std::filesystem::path dir;
  std::string mode = "audify";      // audify | synth | extrapolate
  std::string observable = "vz_bed";  // audify: vz_bed, vz_top or ke_translational
  double diameter = 200e-6;         // m
  double gravity = 9.81;            // m/s^2
  double duration = 3.0;            // s
  analysis::AnalysisWindow window;  // audify: the part of the record to play (none given: where it rings)
  double loudness = sound::kTargetLoudness;  // LUFS
  std::filesystem::path output;     // default DIR/sound-<mode>.wav
  bool force = false;
  // extrapolate
  double layers = 500.0;            // target depth nL (the paper: H/d ~ 500)
  std::string stiffness = "hertz";  // hertz | simulated | a number (kn d/mg)
  double softer = 1.0;              // the target stiffness divided by this
  std::string contact = "paper";    // paper | sphere-sphere
};

// What share of a clip's power lies near its tone and below 100 Hz (Welch at 48 kHz, Hann segments of up to
// 16384 samples, nothing detrended: a drift or an offset is power that is not the tone).
struct ToneShares {
  double tone = 0.0;       // Hz
  double nearTone = 0.0;   // within tone / 1.4 <= f < 1.4 tone
  double below100 = 0.0;   // f < 100 Hz
};
ToneShares toneShares(const std::vector<float>& samples, double tone);

constexpr double kNear = 1.4;  // "near the tone": within this factor of it

// A clip before it is written: its samples, the frequency it is meant to sound at, and what the sidecar says
// of how it was made (JSON members, in order).
struct Clip {
  std::vector<float> samples;
  double tone = 0.0;  // Hz
  io::Json details;
  std::optional<sound::LoudnessNormalisation> loudness;  // audify normalises its own
};

// A loudness in LUFS to 4 decimals, or null (none measured: a silent clip).
io::Json lufs(std::optional<double> v) { return v ? io::fixed(*v, 4) : io::Json(nullptr); }

// The record where the bed rings (or as told), played at the physical scale.
Clip audifyClip(const SonifyOptions& o, const sound::PhysicalScale& scale) {
  const analysis::BedModeReport r = analyseWhereItRings(o.dir, o.window);
  if (r.time.size() < 2) throw sound::SoundError("audify: the window holds too few samples");
  const io::SeriesColumn series = io::readSeries(o.dir / "series.h5", o.observable);
  const double t0 = r.time.front() - 0.5 * r.sampleInterval, t1 = r.time.back() + 0.5 * r.sampleInterval;
  std::vector<double> values;
  for (std::size_t i = 0; i < series.time.size(); ++i) {
    if (series.time[i] >= t0 && series.time[i] <= t1) values.push_back(series.value[i]);
  }
  if (values.size() < 64) throw sound::SoundError("too few samples in the window to audify (64 at least)");
  // The kinetic energy of a vibration about rest swings at twice the velocity's frequency.
  const bool energy = o.observable == "ke_translational";
  const double simulatedTone = energy ? r.keFrequency : r.refinedFrequency;
  sound::AudifyOptions options;
  options.tone = scale.hertz(simulatedTone);
  options.loudness = o.loudness;
  const sound::AudifyResult a = sound::audify(values, r.sampleInterval, scale, o.duration, options);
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
Clip synthClip(const SonifyOptions& o, const sound::PhysicalScale& scale) {
  Clip clip;
  const io::RunRecord run = io::loadRun(o.dir);
  const analysis::BedModeReport mode = analysis::analyseBed(run, {});
  const io::SeriesColumn& vz = run.column("vz_bed");
  const double dt = (vz.time.back() - vz.time.front()) / static_cast<double>(vz.time.size() - 1);
  const analysis::Spectrum s = analysis::welch(vz.value, dt, analysis::segmentLengthFor(vz.value.size()));
  std::vector<std::size_t> maxima;
  for (std::size_t k = 1; k + 1 < s.power.size(); ++k) {
    const double f = s.frequency[k];
    if (f < 0.1 * mode.chainFrequency || f > 3.0 * mode.chainFrequency) continue;
    if (s.power[k] > s.power[k - 1] && s.power[k] >= s.power[k + 1]) maxima.push_back(k);
  }
  std::sort(maxima.begin(), maxima.end(), [&](std::size_t a, std::size_t b) { return s.power[a] > s.power[b]; });
  std::vector<sound::Partial> partials;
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
  clip.samples = sound::synthesise(partials, o.duration);
  clip.tone = partials.front().frequency;
  clip.details["hypothesis"] = "none: the simulated bed's spectral peaks, resynthesised at the physical scale of d";
  clip.details["partials"] = std::move(list);
  clip.details["partials_hz"] = {io::significant(partials.front().frequency, 6)};
  clip.details["from_frequency"] = io::significant(mode.refinedFrequency, 6);
  return clip;
}

// The paper's argument: the measured frequency carried by the chain model of the run's own contact law
// (f ~ sqrt(kn) / nL for linear springs, kn^{1/3} nL^{-5/6} for Hertz) to a real bed's depth and to a
// stiffness (for linear springs the paper's Hertz estimate for glass at this diameter and depth; for the
// Hertz and soft-layer laws glass itself at this diameter), softened by a factor.
Clip extrapolateClip(const SonifyOptions& o, const sound::PhysicalScale& scale) {
  Clip clip;
  const io::RunRecord run = io::loadRun(o.dir);
  const analysis::BedModeReport mode = analysis::analyseBed(run, {});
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
  clip.samples = sound::synthesise({{scale.hertz(target), 1.0}}, o.duration);
  clip.tone = scale.hertz(target);
  using io::significant;
  io::Json& d = clip.details;
  d["hypothesis"] = fmt::format("{} at nL = {:g} layers, d = {:g} m", hypothesis, o.layers, o.diameter);
  d["measured_frequency"] = significant(mode.refinedFrequency, 6);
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

#ifdef BOOMING_WITH_RENDER
// The clip's spectrogram, 0 to 3 times its tone (at least 300 Hz), log power over 60 dB, with the tone's band
// and 100 Hz marked.
void writeClipSpectrogram(const fs::path& path, const std::vector<float>& samples, double tone, const ToneShares& shares,
                          const std::string& name) {
  std::size_t n = 1024;  // a resolution of a twentieth of the tone, within 1024 .. 16384 samples
  while (n < 16384 && static_cast<double>(n) < 20.0 * sound::kSampleRate / tone) n *= 2;
  const std::vector<double> x(samples.begin(), samples.end());
  if (x.size() < 2 * n) return;
  const analysis::Spectrogram g = analysis::spectrogram(x, 1.0 / sound::kSampleRate, n, n / 4);
  const double fmax = std::max(3.0 * tone, 300.0);
  ui::writeFigure(path, 960, 540, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    const double dtColumn = g.columns() > 1 ? g.time[1] - g.time[0] : 1.0;
    std::size_t bins = 0;
    while (bins < g.frequency.size() && g.frequency[bins] <= fmax) ++bins;
    double top = 0.0;
    for (std::size_t j = 0; j < g.columns(); ++j) {
      for (std::size_t k = 0; k < bins; ++k) top = std::max(top, g.at(j, k));
    }
    ui::Plot plot(list, ImVec2(10, 10), ImVec2(size.x - 20, size.y - 20),
                  ui::Axis{g.time.front() - 0.5 * dtColumn, g.time.back() + 0.5 * dtColumn, false, "time, s", 0.0, ""},
                  ui::Axis{0.0, fmax, false, "frequency, Hz", 0.0, ""},
                  fmt::format("{}: tone {:.0f} Hz; power {:.0f}% within x{:g}, {:.1f}% below 100 Hz (log, 60 dB)", name,
                              tone, 100.0 * shares.nearTone, kNear, 100.0 * shares.below100));
    for (std::size_t j = 0; j < g.columns(); ++j) {
      for (std::size_t k = 0; k < bins; ++k) {
        const double p = g.at(j, k);
        const double shade = top > 0.0 && p > 0.0 ? std::clamp(1.0 + std::log10(p / top) / 6.0, 0.0, 1.0) : 0.0;
        const render::Rgba c = render::sequential(shade, 1.0);
        list->AddRectFilled(plot.toScreen(g.time[j] - 0.5 * dtColumn, g.frequency[k] + 0.5 * g.resolution),
                            plot.toScreen(g.time[j] + 0.5 * dtColumn, g.frequency[k] - 0.5 * g.resolution),
                            IM_COL32(c[0], c[1], c[2], 255));
      }
    }
    const double t0 = g.time.front(), t1 = g.time.back();
    plot.line({t0, t1}, {tone, tone}, ui::palette::kPeak, 1.5f);
    plot.line({t0, t1}, {tone / kNear, tone / kNear}, ui::palette::kBand, 1.0f);
    plot.line({t0, t1}, {tone * kNear, tone * kNear}, ui::palette::kBand, 1.0f);
    plot.line({t0, t1}, {100.0, 100.0}, ui::palette::kModel, 1.0f);
    plot.legend({{fmt::format("tone {:.0f} Hz", tone), ui::palette::kPeak}, {fmt::format("x{:g} and /{:g}", kNear, kNear), ui::palette::kBand},
                 {"100 Hz", ui::palette::kModel}});
  });
}
#endif

ToneShares toneShares(const std::vector<float>& samples, double tone) {
  ToneShares s;
  s.tone = tone;
  std::size_t n = 8;
  while (n < 16384 && 2 * n <= samples.size()) n *= 2;
  if (samples.size() < n) return s;
  const std::vector<double> x(samples.begin(), samples.end());
  const analysis::Spectrum spectrum = analysis::welch(x, 1.0 / sound::kSampleRate, n, analysis::Detrend::None);
  s.nearTone = analysis::powerShare(spectrum, tone / kNear, tone * kNear);
  s.below100 = analysis::powerShare(spectrum, 0.0, 100.0);
  return s;
}

int sonifyCommand(const SonifyOptions& o) {
  const sound::PhysicalScale scale{o.diameter, o.gravity};
  const fs::path out = o.output.empty() ? o.dir / ("sound-" + o.mode + ".wav") : o.output;
  if (fs::exists(out) && !o.force) throw sound::SoundError(fmt::format("{} exists: choose another -o or pass --force", out.string()));
  Clip clip = o.mode == "audify" ? audifyClip(o, scale) : o.mode == "synth" ? synthClip(o, scale) : extrapolateClip(o, scale);
  if (!clip.loudness) clip.loudness = sound::normaliseLoudness(clip.samples, o.loudness);
  const sound::LoudnessNormalisation& l = *clip.loudness;
  const ToneShares shares = toneShares(clip.samples, clip.tone);
  sound::writeAudio(out, clip.samples);
  const fs::path sidecar = fs::path(out).replace_extension(".json");
  std::string picture;
#ifdef BOOMING_WITH_RENDER
  const fs::path png = out.parent_path() / (out.stem().string() + "-spectrogram.png");
  writeClipSpectrogram(png, clip.samples, clip.tone, shares, out.filename().string());
  if (fs::exists(png)) picture = png.filename().string();
#endif
  const std::optional<double> modeFrequency = io::readJsonNumber(o.dir / "analysis.json", "refined_frequency");
  const double seconds = static_cast<double>(clip.samples.size()) / sound::kSampleRate;
  io::Json j;
  j["audio"] = out.filename().string();
  j["mode"] = o.mode;
  j["diameter_m"] = io::number(o.diameter);
  j["gravity"] = io::number(o.gravity);
  j["tau_seconds"] = io::significant(scale.tau(), 6);
  j["hz_per_sqrt_g_over_d"] = io::significant(1.0 / scale.tau(), 6);
  for (const auto& [key, value] : clip.details.items()) j[key] = value;
  j["mode_frequency_hz"] = io::significant(modeFrequency ? scale.hertz(*modeFrequency) : 0.0, 6);
  j["tone_hz"] = io::significant(clip.tone, 6);
  j["power_share_near_tone"] = io::fixed(shares.nearTone, 4);
  j["power_share_near_tone_band_hz"] = {io::significant(clip.tone / kNear, 6), io::significant(clip.tone * kNear, 6)};
  j["power_share_below_100hz"] = io::fixed(shares.below100, 4);
  j["power_shares"] = fmt::format("of the clip's power (Welch, Hann segments of up to 16384 samples, not detrended): "
                                  "within a factor {:g} of the tone, and below 100 Hz",
                                  kNear);
  j["loudness"] = {{"target_lufs", io::significant(l.target, 6)},
                   {"measured_lufs", lufs(l.after)},
                   {"at_peak_ceiling_lufs", lufs(l.atCeiling)},
                   {"sample_peak", io::fixed(l.peak, 4)},
                   {"peak_limited", l.peakLimited},
                   {"method", fmt::format("ITU-R BS.1770-4 integrated loudness (K-weighting, 400 ms blocks, 75% overlap, "
                                          "gates at -70 LUFS and -10 LU), our own code; the gain kept the sample peak at "
                                          "or below {:g} (-1 dBFS)",
                                          sound::kPeakCeiling)}};
  j["spectrogram"] = picture.empty() ? io::Json(nullptr) : io::Json(picture);
  j["sample_rate"] = sound::kSampleRate;
  j["seconds"] = io::fixed(seconds, 6);
  j["mapping"] = "a simulated frequency f* sounds at f* sqrt(g/d) Hz";
  io::writeJsonAtomically(sidecar, j);
  fmt::print("wrote {} ({:.2f} s, {} at d = {:g} m: 1 sqrt(g/d) = {:.1f} Hz; the tone at {:.0f} Hz holds {:.0f}% of the "
             "power within x{:g}, {:.1f}% lies below 100 Hz; {} LUFS) and {}{}\n",
             out.string(), seconds, o.mode, o.diameter, 1.0 / scale.tau(), clip.tone, 100.0 * shares.nearTone, kNear,
             100.0 * shares.below100, l.after ? fmt::format("{:.4f}", *l.after) : "null", sidecar.filename().string(),
             picture.empty() ? "" : ", " + picture);
  return 0;
}

}  // namespace

Command addSonify(CLI::App& cli) {
  auto o = std::make_shared<SonifyOptions>();
  auto* cmd = cli.add_subcommand("sonify", "Hear the bed at the physical scale of a grain diameter: WAV or FLAC");
  cmd->add_option("dir", o->dir, "A run folder (series.h5)")->required();
  cmd->add_option("--mode", o->mode,
                  "audify (the signal itself) | synth (a tone at the measured peak) | extrapolate (the tone "
                  "of a real bed by the paper's scaling laws)")
      ->capture_default_str()
      ->check(CLI::IsMember({"audify", "synth", "extrapolate"}));
  cmd->add_option("--layers", o->layers, "extrapolate: the target depth nL")->capture_default_str();
  cmd->add_option("--stiffness", o->stiffness,
                  "extrapolate: hertz (glass at --diameter and --layers) | simulated | a kn d/mg value")
      ->capture_default_str();
  cmd->add_option("--softer", o->softer, "extrapolate: divide the target stiffness by this")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--contact", o->contact, "extrapolate: Hertz prefactor, paper | sphere-sphere")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "sphere-sphere"}));
  cmd->add_option("--observable", o->observable, "The series to audify (vz_bed, vz_top, ke_translational)")
      ->capture_default_str();
  cmd->add_option("--diameter", o->diameter, "Grain diameter d, m")->capture_default_str()->check(CLI::Range(1e-7, 1.0));
  cmd->add_option("--gravity", o->gravity, "g, m/s^2")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--duration", o->duration, "Seconds of sound")->capture_default_str()->check(CLI::Range(0.01, 600.0));
  cmd->add_option("--from", o->window.from,
                  "audify: play from this time on, sqrt(d/g) (default: where the bed rings, as analyse chooses)");
  cmd->add_option("--after-stop", o->window.afterStop, "audify: play from this long after the flow stopped");
  cmd->add_option("--length", o->window.length, "audify: the length of the record played, sqrt(d/g)");
  cmd->add_option("--loudness", o->loudness, "Integrated loudness of the clip (ITU-R BS.1770), LUFS")
      ->capture_default_str()
      ->check(CLI::Range(-60.0, -1.0));
  cmd->add_option("-o,--output", o->output, "Audio file, .wav (float) or .flac (24-bit)");
  cmd->add_flag("--force", o->force, "Replace an existing file");
  return {cmd, [o](const Globals&) { return sonifyCommand(*o); }};
}

}  // namespace booming::app::commands

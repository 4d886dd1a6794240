// booming sonify: a run's bed heard at the physical scale of a grain diameter, as a WAV or FLAC clip with a
// JSON sidecar and, with the renderer built, the clip's spectrogram as a PNG beside it:
//   audify       the record itself where the bed rings (the window rule of `booming analyse`, or --from,
//                --after-stop, --length), high-passed, stretched without a loop, faded (sound/sonify.hpp)
//   synth        a tone from the spectral peaks of the same window
//   extrapolate  the mode measured in that window carried by the paper's scaling laws to a real bed's depth and stiffness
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

#include "analysis/spectrum.hpp"
#include "app/commands/commands.hpp"
#include "io/json.hpp"
#include "io/text_file.hpp"
#include "sound/dsp.hpp"
#include "sound/clips.hpp"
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
  sound::ClipOptions clip;
  std::filesystem::path output;  // default DIR/sound-<mode>.wav
  bool force = false;
};

// A loudness in LUFS to 4 decimals, or null (none measured: a silent clip).
io::Json lufs(std::optional<double> v) { return v ? io::fixed(*v, 4) : io::Json(nullptr); }

#ifdef BOOMING_WITH_RENDER
// The clip's spectrogram, 0 to 3 times its tone (at least 300 Hz), log power over 60 dB, with the tone's band
// and 100 Hz marked.
void writeClipSpectrogram(const fs::path& path, const std::vector<float>& samples, double tone, const sound::ToneShares& shares,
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
                              tone, 100.0 * shares.nearTone, sound::kNear, 100.0 * shares.below100));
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
    plot.line({t0, t1}, {tone / sound::kNear, tone / sound::kNear}, ui::palette::kBand, 1.0f);
    plot.line({t0, t1}, {tone * sound::kNear, tone * sound::kNear}, ui::palette::kBand, 1.0f);
    plot.line({t0, t1}, {100.0, 100.0}, ui::palette::kModel, 1.0f);
    plot.legend({{fmt::format("tone {:.0f} Hz", tone), ui::palette::kPeak}, {fmt::format("x{:g} and /{:g}", sound::kNear, sound::kNear), ui::palette::kBand},
                 {"100 Hz", ui::palette::kModel}});
  });
}
#endif

int sonifyCommand(const SonifyOptions& options) {
  const sound::ClipOptions& o = options.clip;
  const sound::PhysicalScale scale{o.diameter, o.gravity};
  const fs::path out = options.output.empty() ? o.dir / ("sound-" + o.mode + ".wav") : options.output;
  if (fs::exists(out) && !options.force) throw sound::SoundError(fmt::format("{} exists: choose another -o or pass --force", out.string()));
  sound::Clip clip = sound::makeClip(o, scale);
  if (!clip.loudness) clip.loudness = sound::normaliseLoudness(clip.samples, o.loudness);
  const sound::LoudnessNormalisation& l = *clip.loudness;
  const sound::ToneShares shares = sound::toneShares(clip.samples, clip.tone);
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
  j["power_share_near_tone_band_hz"] = {io::significant(clip.tone / sound::kNear, 6), io::significant(clip.tone * sound::kNear, 6)};
  j["power_share_below_100hz"] = io::fixed(shares.below100, 4);
  j["power_shares"] = fmt::format("of the clip's power (Welch, Hann segments of up to 16384 samples, not detrended): "
                                  "within a factor {:g} of the tone, and below 100 Hz",
                                  sound::kNear);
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
             out.string(), seconds, o.mode, o.diameter, 1.0 / scale.tau(), clip.tone, 100.0 * shares.nearTone, sound::kNear,
             100.0 * shares.below100, l.after ? fmt::format("{:.4f}", *l.after) : "null", sidecar.filename().string(),
             picture.empty() ? "" : ", " + picture);
  return 0;
}

}  // namespace

Command addSonify(CLI::App& cli) {
  auto o = std::make_shared<SonifyOptions>();
  auto* cmd = cli.add_subcommand("sonify", "Hear the bed at the physical scale of a grain diameter: WAV or FLAC");
  cmd->add_option("dir", o->clip.dir, "A run folder (series.h5)")->required();
  cmd->add_option("--mode", o->clip.mode,
                  "audify (the signal itself) | synth (a tone at the measured peak) | extrapolate (the tone "
                  "of a real bed by the paper's scaling laws)")
      ->capture_default_str()
      ->check(CLI::IsMember({"audify", "synth", "extrapolate"}));
  cmd->add_option("--layers", o->clip.layers, "extrapolate: the target depth nL")->capture_default_str();
  cmd->add_option("--stiffness", o->clip.stiffness,
                  "extrapolate: hertz (glass at --diameter and --layers) | simulated | a kn d/mg value")
      ->capture_default_str();
  cmd->add_option("--softer", o->clip.softer, "extrapolate: divide the target stiffness by this")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--contact", o->clip.contact, "extrapolate: Hertz prefactor, paper | sphere-sphere")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "sphere-sphere"}));
  cmd->add_option("--observable", o->clip.observable, "The series to audify (vz_bed, vz_top, ke_translational)")
      ->capture_default_str();
  cmd->add_option("--diameter", o->clip.diameter, "Grain diameter d, m")->capture_default_str()->check(CLI::Range(1e-7, 1.0));
  cmd->add_option("--gravity", o->clip.gravity, "g, m/s^2")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--duration", o->clip.duration, "Seconds of sound")->capture_default_str()->check(CLI::Range(0.01, 600.0));
  cmd->add_option("--from", o->clip.window.from,
                  "Take the record from this time on, sqrt(d/g) (default: where the bed rings, as analyse chooses)");
  cmd->add_option("--after-stop", o->clip.window.afterStop, "Take the record from this long after the flow stopped");
  cmd->add_option("--length", o->clip.window.length, "The length of the record taken, sqrt(d/g)");
  cmd->add_option("--loudness", o->clip.loudness, "Integrated loudness of the clip (ITU-R BS.1770), LUFS")
      ->capture_default_str()
      ->check(CLI::Range(-60.0, -1.0));
  cmd->add_option("-o,--output", o->output, "Audio file, .wav (float) or .flac (24-bit)");
  cmd->add_flag("--force", o->force, "Replace an existing file");
  return {cmd, [o](const Globals&) { return sonifyCommand(*o); }};
}

}  // namespace booming::app::commands

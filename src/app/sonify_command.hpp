#pragma once
// booming sonify: a run's bed heard at the physical scale of a grain diameter, as a WAV or FLAC clip with a
// JSON sidecar and, with the renderer built, the clip's spectrogram as a PNG beside it:
//   audify       the record itself where the bed rings (the window rule of `booming analyse`, or --from,
//                --after-stop, --length), high-passed, stretched without a loop, faded (sound/sonify.hpp)
//   synth        a tone from the record's spectral peaks
//   extrapolate  the measured tone carried by the paper's scaling laws to a real bed's depth and stiffness
// Every clip is normalised to the same loudness (BS.1770 integrated, EBU R128's -23 LUFS by default), and its
// sidecar states the share of its power near its tone (within a factor 1.4) and below 100 Hz.

#include <filesystem>
#include <string>
#include <vector>

#include "analysis/bed_modes.hpp"
#include "sound/dsp.hpp"

namespace booming::app {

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

int sonifyCommand(const SonifyOptions& options);

}  // namespace booming::app

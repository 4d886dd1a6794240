#pragma once
// The clips `booming sonify` makes of a run (a folder with series.h5 and state.h5), before they are written:
//   audify       the record itself where the bed rings (the window rule of `booming analyse`, or a window given),
//                high-passed, stretched without a loop, faded (sonify.hpp)
//   synth        a tone from the spectral peaks of the same window
//   extrapolate  the mode measured in that window carried by the paper's scaling laws to a real bed's depth
//                and stiffness
// All three take the record where the bed rings (or the window given), so that the tone is the mode's, not a
// stopping flow's.
// Each clip says what share of its power lies near its tone and below 100 Hz.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/bed_modes.hpp"
#include "io/json.hpp"
#include "sound/dsp.hpp"
#include "sound/sonify.hpp"

namespace booming::sound {

// What to make of which run (the options of `booming sonify`).
struct ClipOptions {
  std::filesystem::path dir;
  std::string mode = "audify";      // audify | synth | extrapolate
  std::string observable = "vz_bed";  // audify: vz_bed, vz_top or ke_translational
  double diameter = 200e-6;         // m
  double gravity = 9.81;            // m/s^2
  double duration = 3.0;            // s
  analysis::AnalysisWindow window;  // the part of the record taken (none given: where it rings)
  double loudness = kTargetLoudness;  // LUFS
  // extrapolate
  double layers = 500.0;            // target depth nL (the paper: H/d ~ 500)
  std::string stiffness = "hertz";  // hertz | simulated | a number (kn d/mg)
  double softer = 1.0;              // the target stiffness divided by this
  std::string contact = "paper";    // paper | sphere-sphere
};

// A clip before it is written: its samples, the frequency it is meant to sound at, and what the sidecar says
// of how it was made (JSON members, in order).
struct Clip {
  std::vector<float> samples;
  double tone = 0.0;  // Hz
  io::Json details;
  std::optional<LoudnessNormalisation> loudness;  // audify normalises its own
};

// The clip of o.mode (audify, synth or extrapolate) at the physical scale.
Clip makeClip(const ClipOptions& o, const PhysicalScale& scale);
Clip audifyClip(const ClipOptions& o, const PhysicalScale& scale);
Clip synthClip(const ClipOptions& o, const PhysicalScale& scale);
Clip extrapolateClip(const ClipOptions& o, const PhysicalScale& scale);

// What share of a clip's power lies near its tone and below 100 Hz (Welch at 48 kHz, Hann segments of up to
// 16384 samples, nothing detrended: a drift or an offset is power that is not the tone).
struct ToneShares {
  double tone = 0.0;       // Hz
  double nearTone = 0.0;   // within tone / 1.4 <= f < 1.4 tone
  double below100 = 0.0;   // f < 100 Hz
};
ToneShares toneShares(const std::vector<float>& samples, double tone);
inline constexpr double kNear = 1.4;  // "near the tone": within this factor of it

}  // namespace booming::sound

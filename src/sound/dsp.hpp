#pragma once
// The signal processing of a clip at 48 kHz: a zero-phase Butterworth high-pass (what is not sound out),
// fades, and loudness after ITU-R BS.1770-4 (K-weighting, 400 ms blocks with 75% overlap, the absolute gate
// at -70 LUFS and the relative gate 10 LU below), to which a clip is normalised (EBU R128's -23 LUFS
// unless told otherwise) instead of to its peak.

#include <numbers>
#include <optional>
#include <vector>

namespace booming::sound {

inline constexpr double kPi = std::numbers::pi;
inline constexpr int kSampleRate = 48000;    // Hz, every clip
inline constexpr double kTargetLoudness = -23.0;  // LUFS: EBU R128's programme loudness
inline constexpr double kPeakCeiling = 0.891;     // -1 dBFS sample peak, EBU R128's ceiling

// One biquad section: y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2 (a0 = 1).
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
};

// Filters `x` in place through the sections in turn, from rest.
void filter(const std::vector<Biquad>& sections, std::vector<float>& x);

// --- high-pass ---------------------------------------------------------------------------------------------
// A fourth-order Butterworth high-pass at `cutoff` Hz (two sections, bilinear with the cutoff prewarped).
// Throws std::invalid_argument unless 0 < cutoff < 0.45 rate.
std::vector<Biquad> butterworthHighPass(double cutoff, int rate = kSampleRate);
// Its gain |H(f)| for one pass: 1 / sqrt(1 + (tan(pi fc / rate) / tan(pi f / rate))^8), 1/sqrt(2) at fc.
double highPassGain(double cutoff, double frequency, int rate = kSampleRate);
// The high-pass run forward, then backward (zero phase: the gain is highPassGain^2, -6 dB at the cutoff, and a
// tone keeps its waveform), over the samples extended at both ends by odd reflection so the ends do not ring.
void highPassZeroPhase(std::vector<float>& x, double cutoff, int rate = kSampleRate);

// Raised-cosine fade in over the first `in` seconds and out over the last `out` seconds (each at most half
// the clip).
void fade(std::vector<float>& x, double in, double out, int rate = kSampleRate);

// --- loudness ----------------------------------------------------------------------------------------------
// BS.1770-4's K-weighting at `rate`: the head's high shelf (+4 dB above ~1.7 kHz), then the RLB high-pass
// (~38 Hz); at 48 kHz exactly the standard's tabulated coefficients.
std::vector<Biquad> kWeighting(int rate = kSampleRate);
// The gated integrated loudness of a mono clip, LUFS (a 997 Hz sine of amplitude 1 reads -3.01); a clip
// shorter than one block is one block. No value for silence (every block below the absolute gate).
std::optional<double> integratedLoudness(const std::vector<float>& x, int rate = kSampleRate);

struct LoudnessNormalisation {
  double target = kTargetLoudness;  // LUFS
  std::optional<double> atCeiling;  // the clip's loudness with its sample peak at the ceiling, LUFS (none: silent)
  std::optional<double> after;      // measured again once scaled, LUFS
  double gainDb = 0.0;              // the gain applied
  double peak = 0.0;                // the sample peak after it, full scale 1
  bool peakLimited = false;         // the gain was lowered to keep the peak at `ceiling`
};
// Scales the clip to `target` LUFS, or less if its sample peak would pass `ceiling` (the clip's own units do not
// matter); silence is left alone.
LoudnessNormalisation normaliseLoudness(std::vector<float>& x, double target = kTargetLoudness,
                                        double ceiling = kPeakCeiling, int rate = kSampleRate);

}  // namespace booming::sound

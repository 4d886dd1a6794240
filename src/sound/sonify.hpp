#pragma once
// Sonification at the physical scale of a grain diameter d: the time unit tau = sqrt(d/g) seconds, the
// frequency unit sqrt(g/d) Hz, so a simulated frequency f* sounds at f* sqrt(g/d) Hz exactly.
//   audify: the bed's signal itself, taken from simulated time to audio time (tau per unit), resampled to
//           48 kHz by libswresample, high-passed well below its tone, stretched to the clip's length by the
//           granular extension of the video's soundtrack (no loop, so no seam that repeats), faded, and
//           normalised in loudness (sound/dsp.hpp)
//   synth:  a tone of any length from measured spectral peaks, with a natural attack and decay

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "sound/dsp.hpp"

namespace booming::sound {

struct SoundError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PhysicalScale {
  double diameter = 200e-6;  // m
  double gravity = 9.81;     // m/s^2
  double tau() const;        // sqrt(d/g), seconds per simulated time unit
  double hertz(double simulatedFrequency) const { return simulatedFrequency / tau(); }
};

struct AudifyOptions {
  double tone = 0.0;             // Hz: the frequency the record rings at, heard at this scale (its mode); > 0
  double highPass = 1.0 / 3.0;   // the high-pass cutoff as a fraction of the tone
  double loudness = kTargetLoudness;  // LUFS
  double fadeIn = 0.02;          // s
  double fadeOut = 0.1;          // s
};

struct AudifyResult {
  std::vector<float> samples;  // mono, 48 kHz, at the loudness asked (or below it, at the peak ceiling)
  double recordSeconds = 0.0;  // the record's length at the physical scale
  int sourceRate = 0;          // the record's sample rate at the physical scale, Hz (rounded)
  double highPassHz = 0.0;     // the zero-phase fourth-order Butterworth's cutoff
  double stretch = 1.0;        // clip seconds per record second (1: the record as it is, cut to the duration)
  double grainSeconds = 0.0;   // the granular extension's grains (4 periods of the tone; 0: none)
  LoudnessNormalisation loudness;
};

// `values` sampled every `interval` simulated time units, played at `scale`, `duration` seconds long
// (0: the record's own length). The record is linearly detrended, resampled, high-passed at
// options.highPass x options.tone; when shorter than the duration it is stretched by grains of 4 periods of
// the tone, each taken where the read position has reached (moving evenly through the record over the clip) at
// the offset that best continues the last one (WSOLA, as granularTrack), so the pitch is the physical one and
// nothing repeats; then faded in and out and normalised in loudness. Throws SoundError when the record is too
// short to play (< 64 samples, or to stretch: about 5.2 periods of the tone) or its rate at this scale is off
// limits.
AudifyResult audify(const std::vector<double>& values, double interval, const PhysicalScale& scale, double duration,
                    const AudifyOptions& options);

struct Partial {
  double frequency = 0.0;  // Hz
  double amplitude = 1.0;  // relative
  double width = 0.0;      // Hz: the spectral peak's half-power width (0: a pure tone)
};
// A chord of partials, `duration` seconds, with a 30 ms attack and an exponential release over the last
// 30%; a partial of width w is 7 tones spread over +-w (Gaussian weights, fixed phases), whose beating gives
// the peak its width. Peak-normalised to 0.9.
std::vector<float> synthesise(const std::vector<Partial>& partials, double duration);

// An audio track in sync with a video of the run: video frame k shows simulated time frameTimes[k] for
// 1/fps seconds; meanwhile the track plays, at the physical scale, the record around that time (a window of
// `windowUnits` simulated time units, resampled to 48 kHz) as overlapping Hann grains (granular extension:
// the pitch is the physical one, the loudness follows the bed's agitation in the picture). Each grain starts
// near the picture's time at the offset (within 0.6 periods of `modeFrequency`, cycles per sqrt(d/g), or
// half a window when 0) that best continues the previous grain's waveform (WSOLA), so the tone goes on
// without phase jumps (no comb at the grain rate). Peak-normalised to 0.9 over the whole track; exactly frames / fps seconds long.
std::vector<float> granularTrack(const std::vector<double>& values, const std::vector<double>& valueTimes,
                                 const std::vector<double>& frameTimes, int fps, const PhysicalScale& scale,
                                 double windowUnits, double modeFrequency);

// Writes mono float samples at 48 kHz as WAV (32-bit float) or FLAC (24-bit), by the file's extension,
// through libavformat; under a temporary name, then renamed.
void writeAudio(const std::filesystem::path& path, const std::vector<float>& samples);

}  // namespace booming::sound

#pragma once
// Spectra of sampled time series (FFTW): Welch power spectral densities, magnitude-squared coherence, and
// the bed's spectral peak against its background. Frequencies in cycles per unit of the sample interval
// (cycles per sqrt(d/g) for a run's series).

#include <cstddef>
#include <complex>
#include <vector>

namespace booming::analysis {

struct Spectrum {
  std::vector<double> frequency;  // cycles per time unit, 0 .. Nyquist
  std::vector<double> power;      // one-sided PSD, (unit of x)^2 per (cycle per time unit)
  std::size_t segments = 0;
  double resolution = 0.0;        // frequency bin width
};

// Welch's estimate: Hann-windowed segments of `segmentLength` samples with 50% overlap, each linearly
// detrended (a slowly stopping flow would otherwise leak into every bin). Throws std::invalid_argument
// unless 8 <= segmentLength <= x.size() and dt > 0.
Spectrum welch(const std::vector<double>& x, double dt, std::size_t segmentLength);
// The same with the segments' trend kept (Detrend::None): for a sound, whose drift and offset are power too.
enum class Detrend { Linear, None };
Spectrum welch(const std::vector<double>& x, double dt, std::size_t segmentLength, Detrend detrend);

// A spectrogram, for peaks that drift (a bed that slows, stops and compacts rings lower as it goes):
// Hann-windowed, linearly detrended segments of `segmentLength` samples every `hop` samples, each one's
// one-sided PSD on welch()'s scale (one segment). Column j is centred on time[j] (from the first sample,
// in the units of dt); power[j * frequency.size() + k]. Throws std::invalid_argument like welch, or for
// hop = 0.
struct Spectrogram {
  std::vector<double> time, frequency, power;
  double resolution = 0.0;
  std::size_t columns() const { return time.size(); }
  double at(std::size_t column, std::size_t bin) const { return power[column * frequency.size() + bin]; }
};
Spectrogram spectrogram(const std::vector<double>& x, double dt, std::size_t segmentLength, std::size_t hop);

// Magnitude-squared coherence |Sxy|^2 / (Sxx Syy) per frequency bin of the same Welch segmentation.
std::vector<double> coherence(const std::vector<double>& x, const std::vector<double>& y, double dt,
                              std::size_t segmentLength);

// A segment length giving at least `segments` half-overlapping segments, as a power of two.
std::size_t segmentLengthFor(std::size_t samples, std::size_t segments = 8);

struct Peak {
  std::size_t index = 0;
  double frequency = 0.0;
  double power = 0.0;
  double background = 0.0;  // median PSD over [f/2, 2f] outside |f' - f| < 0.2 f
  double ratio = 0.0;       // power / background
};

// The frequency of the highest peak of a Hann-windowed, linearly detrended periodogram of the whole series,
// zero-padded `padding` times, within [fmin, fmax]: finer than a Welch bin (for a ringing bed whose
// frequency is all that is wanted). Throws std::invalid_argument like welch.
double refinedPeakFrequency(const std::vector<double>& x, double dt, double fmin, double fmax, std::size_t padding = 8);

// A drifting peak followed in time (a spectrogram's ridge): at each time of `at`, refinedPeakFrequency of the
// samples x (at times `time`, evenly spaced) within [t - before, t + after], clipped to the record, searched
// in [fmin, fmax]; `fallback` where the window holds fewer than 64 samples.
std::vector<double> peakTrack(const std::vector<double>& x, const std::vector<double>& time, const std::vector<double>& at,
                              double before, double after, double fmin, double fmax, double fallback);

// Welch cross-spectral densities of two series of equal length on the same segmentation as welch(): per
// bin, Sxy = <X Y*>, Sxx, Syy (one-sided, same scale as welch). x's response relative to y at bin k is
// Sxy / Syy: its modulus the amplitude ratio, its argument the phase by which x leads y.
struct CrossSpectrum {
  std::vector<double> frequency;
  std::vector<std::complex<double>> xy;
  std::vector<double> xx, yy;
  double coherence(std::size_t k) const;
};
CrossSpectrum crossSpectrum(const std::vector<double>& x, const std::vector<double>& y, double dt, std::size_t segmentLength);

// The least-squares sinusoid a cos(2 pi f t) + b sin(2 pi f t) + c + e t over the samples x_i at t = i dt:
// amplitude sqrt(a^2 + b^2), phase atan2(-b, a) (of cos(2 pi f t + phase)), and the r.m.s. residual.
struct SinusoidFit {
  double amplitude = 0.0;
  double phase = 0.0;      // radians
  double residual = 0.0;   // r.m.s. of x minus the fit
};
SinusoidFit fitSinusoid(const std::vector<double>& x, double dt, double frequency);

// sqrt of the PSD integrated over [fmin, fmax]: the r.m.s. of the signal in that band.
double bandRms(const Spectrum& spectrum, double fmin, double fmax);

// The share of the spectrum's power (every bin, 0 Hz included) in fmin <= f < fmax.
double powerShare(const Spectrum& spectrum, double fmin, double fmax);

// The refined peak frequency of the whole series (refinedPeakFrequency) and its uncertainty: the standard
// error of the same estimate over `pieces` consecutive non-overlapping pieces of the series (their scatter
// over sqrt(pieces)), searched within +-30% of the whole series' peak.
struct PeakEstimate {
  double frequency = 0.0;
  double uncertainty = 0.0;
  std::size_t pieces = 0;
};
PeakEstimate estimatePeak(const std::vector<double>& x, double dt, double fmin, double fmax, std::size_t pieces = 4);

// The highest bin with fmin <= f <= fmax. Throws std::invalid_argument when the band holds no bin.
Peak findPeak(const Spectrum& spectrum, double fmin, double fmax);

}  // namespace booming::analysis

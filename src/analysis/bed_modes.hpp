#pragma once
// The lowest vertical mode of a run's bed, from its series and its state: the spectral peak of the mean vertical
// velocity against its background, and the coherence of the bottom and top layers' vertical velocities at
// that frequency (the lowest mode moves the whole depth in phase), compared with the chain model
// f = sqrt(kn) / (4 nL).

#include <numbers>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "analysis/spectrum.hpp"
#include "io/h5md.hpp"

namespace booming::analysis {

struct BedModeReport {
  double from = 0.0;             // first sample time analysed, sqrt(d/g)
  std::size_t samples = 0;
  double sampleInterval = 0.0;   // sqrt(d/g)
  std::size_t segment = 0;       // Welch segment length, samples
  double resolution = 0.0;       // cycles per sqrt(d/g)
  double layers = 0.0;           // nL
  double kn = 0.0;               // mg/d
  double chainFrequency = 0.0;   // sqrt(kn) / (4 nL)
  double stopTime = -1.0;        // when |vx_bed| fell below 1e-2 sqrt(gd) for good (-1: it never did)
  double peakFrequency = 0.0;    // of vz_bed (Welch bin), cycles per sqrt(d/g)
  double refinedFrequency = 0.0; // the same peak from a zero-padded periodogram of the whole window
  double peakRatio = 0.0;        // peak PSD / background (median over [f/2, 2f] outside +-20%)
  double coherence = 0.0;        // bottom-top layer coherence at the peak
  std::size_t bottomLayer = 0;   // layer bins used (index k: k w <= z < (k+1) w)
  std::size_t topLayer = 0;
  // The peak's uncertainty: the standard error of the refined frequency over 4 consecutive pieces.
  double frequencyUncertainty = 0.0;
  // The oscillation's size two ways: the least-squares sinusoid of vz_bed at the refined frequency (the
  // amplitude the report uses), and the r.m.s. of vz_bed within +-20% of it (band-integrated PSD), sqrt(gd).
  double amplitude = 0.0;
  double bandRms = 0.0;
  // The kinetic energy per mobile grain (ke_translational): its peak near f_v or 2 f_v, the ratio to
  // f_v (2 for a harmonic vibration about rest, 1 when a mean motion beats with it) and its amplitude, mg d.
  double keFrequency = 0.0;
  double keFrequencyUncertainty = 0.0;
  double keAmplitude = 0.0;
  double keOverVz = 0.0;
  double keProminenceAtFv = 0.0;   // the KE spectrum's peak over its background near f_v ...
  double keProminenceAt2Fv = 0.0;  // ... and near 2 f_v
  // Mode shape: each filled layer's vz against the top layer's at the peak (cross-spectrum), next to the
  // quarter wave sin(pi (z - base) / (2 (surface - base))) of a bed fixed below and free above.
  struct Layer {
    double z = 0.0;          // bin centre, d
    double amplitude = 0.0;  // |S_kt| / S_tt: relative to the top layer
    double phase = 0.0;      // degrees by which the layer leads the top
    double coherence = 0.0;
    double quarterWave = 0.0;
  };
  std::vector<Layer> modeShape;
  // Depth profiles averaged over the analysed window, per bin of height (bins up to 1 d above the surface;
  // empty for a series written before the profiles existed).
  struct Profile {
    double z = 0.0;            // bin centre, d
    double vx = 0.0;           // mean downslope velocity of the mobile grains, sqrt(g d)
    double phi = 0.0;          // solid fraction
    double temperature = 0.0;  // granular temperature, g d
    // The stress (m g / d^2, compressive positive; NaN for a series without it) and the weight per area of
    // what lies above the bin's centre, times cos theta (from the solid fraction and the grains' density).
    double stressXx = NAN, stressYy = NAN, stressZz = NAN, stressXz = NAN;
    double overburden = NAN;
  };
  std::vector<Profile> profiles;
  // The steady-flow balance over the bulk (bins from 2 d above the base to 3 d below the surface): there
  // -stress_xz / stress_zz = tan theta and stress_zz = the overburden, whatever the flow's rheology, once the
  // flow is steady and uniform (a decelerating flow's shear stress exceeds it by rho a_x per unit depth).
  struct StressBalance {
    bool measured = false;
    double theta = 0.0;           // degrees (the run's final theta)
    double from = 0.0, to = 0.0;  // the bulk's bins, d
    std::size_t bins = 0;
    double friction = 0.0;        // -stress_xz / stress_zz, mean over the bulk's bins ...
    double frictionSpread = 0.0;  // ... and their standard deviation
    double frictionSlope = 0.0;   // the least-squares slope of -stress_xz against stress_zz over the bulk
    double weightRatio = 0.0;     // stress_zz / overburden, mean over the bulk's bins
    double weightSpread = 0.0;
    double tanTheta() const { return std::tan(theta * std::numbers::pi / 180.0); }
  };
  StressBalance stressBalance;
  double baseHeight = 0.0;     // top of the fixed base (highest fixed grain's top), d
  double surfaceHeight = 0.0;  // 99th percentile of the mobile grains' tops, d
  double modeShapeDeviation = 0.0;  // r.m.s. of amplitude - quarter wave over the layers
  // What the plots and spectrum.h5 show (not in the JSON).
  Spectrum vzSpectrum, keSpectrum;
  Spectrogram vzSpectrogram;  // of the window's vz_bed: segments of `segment` samples every segment / 4 (times from `from`)
  std::vector<double> time, vz, ke;  // the analysed window
  std::vector<double> coherenceSpectrum;  // bottom-top, per bin of vzSpectrum
  // How the window was chosen, and whether the peak passed the detection gate (set by the caller that
  // applies it; empty: not judged).
  std::string windowRule;
  std::string detection;
  bool detected = false;
  std::string json() const;
};

struct AnalysisWindow {
  double from = 0.0;                   // first sample time, sqrt(d/g); 0: the whole record
  std::optional<double> afterStop;     // instead: this long after the flow stopped (|vx_bed| < 1e-2 for good)
  std::optional<double> length;        // window length, sqrt(d/g) (default: to the end)
};

// Analyses a run's series over `window`, with kn, nL and the bed's heights from its state (io::loadRun reads
// a run's folder). Throws std::runtime_error naming what is missing (too few samples, a flow that never stopped,
// too few filled layers) and io::FormatError for an observable the series lacks.
BedModeReport analyseBed(const io::RunRecord& run, const AnalysisWindow& window = {});
// The same of the run in `dir` (read by io::loadRun: no series.h5 is a std::runtime_error).
BedModeReport analyseBed(const std::filesystem::path& dir, const AnalysisWindow& window = {});

}  // namespace booming::analysis

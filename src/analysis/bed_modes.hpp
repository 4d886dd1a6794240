#pragma once
// The lowest vertical mode of a run's bed, from its series.h5: the spectral peak of the mean vertical
// velocity against its background, and the coherence of the bottom and top layers' vertical velocities at
// that frequency (the lowest mode moves the whole depth in phase), compared with the chain model
// f = sqrt(kn) / (4 nL).

#include <filesystem>
#include <optional>
#include <string>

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
  std::string json() const;
};

struct AnalysisWindow {
  double from = 0.0;                   // first sample time, sqrt(d/g); 0: the whole record
  std::optional<double> afterStop;     // instead: this long after the flow stopped (|vx_bed| < 1e-2 for good)
  std::optional<double> length;        // window length, sqrt(d/g) (default: to the end)
};

// Analyses `dir`/series.h5 over `window`, with kn and nL from `dir`/state.h5. Throws std::runtime_error
// naming what is missing (no series, too few samples, a flow that never stopped).
BedModeReport analyseBed(const std::filesystem::path& dir, const AnalysisWindow& window = {});

}  // namespace booming::analysis

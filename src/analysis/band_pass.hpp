#pragma once
// A second-order band-pass filter (the "constant 0 dB peak gain" biquad of R. Bristow-Johnson's audio EQ
// cookbook): gain 1 and phase 0 at the centre f0, |H| = 1 / sqrt(1 + Q^2 (f/f0 - f0/f)^2) around it with
// Q = f0 / bandwidth. Used as the video's mode filter: each grain's vz band-passed around the bed's mode,
// so the in-phase flashing of the mode stands out of the flow's noise. A bank filters many channels (grains)
// one sample at a time (causal, for a live pipeline); forward then backward gives zero phase (offline).

#include <cstddef>
#include <vector>

namespace booming::analysis {

struct BandPassDesign {
  double b0 = 0.0;  // b1 = 0, b2 = -b0
  double a1 = 0.0;
  double a2 = 0.0;
};

// centre and bandwidth in cycles per unit time, sampleRate in samples per unit time. Throws
// std::invalid_argument unless 0 < centre < 0.45 sampleRate and 0 < bandwidth.
BandPassDesign designBandPass(double centre, double bandwidth, double sampleRate);

// |H(f)| of one pass of the design.
double bandPassGain(const BandPassDesign& design, double frequency, double sampleRate);

class BandPassBank {
 public:
  explicit BandPassBank(std::size_t channels = 0);
  // A new design keeps the filter's state (a live centre frequency may move).
  void setDesign(const BandPassDesign& design) { m_design = design; }
  // Filters one sample of every channel in place: values[c] for c < channels.
  void step(float* values);
  void reset();
  std::size_t channels() const { return m_x1.size(); }

 private:
  BandPassDesign m_design;
  std::vector<float> m_x1, m_x2, m_y1, m_y2;
};

// Zero-phase filtering of samples[t * channels + c] (time-major, all channels at once): forward, then
// backward, so the gain is |H|^2 and the phase 0 at every frequency.
void filterForwardBackward(const BandPassDesign& design, std::vector<float>& samples, std::size_t channels);
// The same with a design per time step (a centre that follows a drifting mode), used at step t both ways.
void filterForwardBackward(const std::vector<BandPassDesign>& designs, std::vector<float>& samples, std::size_t channels);

}  // namespace booming::analysis

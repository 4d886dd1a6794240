#include "band_pass.hpp"

#include <numbers>
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "core/units.hpp"

namespace booming::analysis {

namespace {
using core::kPi;
}

BandPassDesign designBandPass(double centre, double bandwidth, double sampleRate) {
  if (!(sampleRate > 0.0) || !(centre > 0.0) || !(centre < 0.45 * sampleRate)) {
    throw std::invalid_argument("a band-pass at " + std::to_string(centre) + " needs a sampling rate above " +
                                std::to_string(centre / 0.45) + " (it is " + std::to_string(sampleRate) +
                                "): sample more often");
  }
  if (!(bandwidth > 0.0)) throw std::invalid_argument("a band-pass needs a positive bandwidth");
  const double w0 = 2.0 * kPi * centre / sampleRate;
  const double alpha = std::sin(w0) * bandwidth / (2.0 * centre);  // sin(w0) / (2 Q)
  const double a0 = 1.0 + alpha;
  return {alpha / a0, -2.0 * std::cos(w0) / a0, (1.0 - alpha) / a0};
}

double bandPassGain(const BandPassDesign& d, double frequency, double sampleRate) {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * kPi * frequency / sampleRate);
  const std::complex<double> z2 = z1 * z1;
  return std::abs(d.b0 * (1.0 - z2) / (1.0 + d.a1 * z1 + d.a2 * z2));
}

BandPassBank::BandPassBank(std::size_t channels)
    : m_x1(channels, 0.0f), m_x2(channels, 0.0f), m_y1(channels, 0.0f), m_y2(channels, 0.0f) {}

void BandPassBank::step(float* values) {
  const auto b0 = static_cast<float>(m_design.b0), a1 = static_cast<float>(m_design.a1),
             a2 = static_cast<float>(m_design.a2);
  for (std::size_t c = 0; c < m_x1.size(); ++c) {
    const float x = values[c];
    const float y = b0 * (x - m_x2[c]) - a1 * m_y1[c] - a2 * m_y2[c];
    m_x2[c] = m_x1[c];
    m_x1[c] = x;
    m_y2[c] = m_y1[c];
    m_y1[c] = y;
    values[c] = y;
  }
}

void BandPassBank::reset() {
  for (auto* v : {&m_x1, &m_x2, &m_y1, &m_y2}) v->assign(v->size(), 0.0f);
}

void filterForwardBackward(const BandPassDesign& design, std::vector<float>& samples, std::size_t channels) {
  if (channels == 0) return;
  filterForwardBackward(std::vector<BandPassDesign>(samples.size() / channels, design), samples, channels);
}

void filterForwardBackward(const std::vector<BandPassDesign>& designs, std::vector<float>& samples, std::size_t channels) {
  if (channels == 0) return;
  const std::size_t steps = std::min(samples.size() / channels, designs.size());
  BandPassBank bank(channels);
  for (std::size_t t = 0; t < steps; ++t) {
    bank.setDesign(designs[t]);
    bank.step(&samples[t * channels]);
  }
  bank.reset();
  for (std::size_t t = steps; t-- > 0;) {
    bank.setDesign(designs[t]);
    bank.step(&samples[t * channels]);
  }
}

}  // namespace booming::analysis

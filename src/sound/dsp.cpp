#include "sound/dsp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace booming::sound {

namespace {

double sampleRate(int rate) {
  if (rate <= 0) throw std::invalid_argument("the sample rate must be positive");
  return static_cast<double>(rate);
}

}  // namespace

void filter(const std::vector<Biquad>& sections, std::vector<float>& x) {
  for (const Biquad& s : sections) {
    double x1 = 0.0, x2 = 0.0, y1 = 0.0, y2 = 0.0;
    for (float& v : x) {
      const double in = v;
      const double out = s.b0 * in + s.b1 * x1 + s.b2 * x2 - s.a1 * y1 - s.a2 * y2;
      x2 = x1;
      x1 = in;
      y2 = y1;
      y1 = out;
      v = static_cast<float>(out);
    }
  }
}

// --- high-pass ---------------------------------------------------------------------------------------------

std::vector<Biquad> butterworthHighPass(double cutoff, int rate) {
  const double fs = sampleRate(rate);
  if (!(cutoff > 0.0) || !(cutoff < 0.45 * fs)) {
    throw std::invalid_argument("high-pass: the cutoff " + std::to_string(cutoff) + " Hz must lie in (0, 0.45 x the rate)");
  }
  // The analog fourth-order Butterworth as two second-order sections (Q = 1 / (2 cos(pi/8)), 1 / (2 cos(3 pi/8))),
  // each by the bilinear transform (R. Bristow-Johnson's cookbook high-pass).
  std::vector<Biquad> sections;
  const double w0 = 2.0 * kPi * cutoff / fs;
  for (const double q : {1.0 / (2.0 * std::cos(kPi / 8.0)), 1.0 / (2.0 * std::cos(3.0 * kPi / 8.0))}) {
    const double alpha = std::sin(w0) / (2.0 * q);
    const double c = std::cos(w0);
    const double a0 = 1.0 + alpha;
    sections.push_back({0.5 * (1.0 + c) / a0, -(1.0 + c) / a0, 0.5 * (1.0 + c) / a0, -2.0 * c / a0, (1.0 - alpha) / a0});
  }
  return sections;
}

double highPassGain(double cutoff, double frequency, int rate) {
  const double fs = sampleRate(rate);
  if (!(frequency > 0.0)) return 0.0;
  const double r = std::tan(kPi * cutoff / fs) / std::tan(kPi * std::min(frequency, 0.5 * fs * (1.0 - 1e-12)) / fs);
  return 1.0 / std::sqrt(1.0 + std::pow(r, 8.0));
}

void highPassZeroPhase(std::vector<float>& x, double cutoff, int rate) {
  const std::vector<Biquad> sections = butterworthHighPass(cutoff, rate);
  const std::size_t n = x.size();
  if (n < 2) return;
  // Odd reflection (2 x0 - x_i) over four periods of the cutoff: continuous in value and slope at the joins.
  const std::size_t pad = std::min(n - 1, static_cast<std::size_t>(std::ceil(4.0 * sampleRate(rate) / cutoff)));
  std::vector<float> y;
  y.reserve(n + 2 * pad);
  for (std::size_t i = pad; i >= 1; --i) y.push_back(2.0f * x.front() - x[i]);
  y.insert(y.end(), x.begin(), x.end());
  for (std::size_t i = 1; i <= pad; ++i) y.push_back(2.0f * x.back() - x[n - 1 - i]);
  filter(sections, y);
  std::reverse(y.begin(), y.end());
  filter(sections, y);
  std::reverse(y.begin(), y.end());
  std::copy(y.begin() + static_cast<std::ptrdiff_t>(pad), y.begin() + static_cast<std::ptrdiff_t>(pad + n), x.begin());
}

void fade(std::vector<float>& x, double in, double out, int rate) {
  const double fs = sampleRate(rate);
  const std::size_t half = x.size() / 2;
  const auto inCount = std::min(half, static_cast<std::size_t>(std::lround(std::max(0.0, in) * fs)));
  const auto outCount = std::min(half, static_cast<std::size_t>(std::lround(std::max(0.0, out) * fs)));
  for (std::size_t i = 0; i < inCount; ++i) {
    x[i] *= static_cast<float>(0.5 - 0.5 * std::cos(kPi * static_cast<double>(i) / static_cast<double>(inCount)));
  }
  for (std::size_t i = 0; i < outCount; ++i) {
    x[x.size() - 1 - i] *= static_cast<float>(0.5 - 0.5 * std::cos(kPi * static_cast<double>(i) / static_cast<double>(outCount)));
  }
}

// --- loudness ----------------------------------------------------------------------------------------------

std::vector<Biquad> kWeighting(int rate) {
  const double fs = sampleRate(rate);
  // The analog prototypes behind BS.1770's 48 kHz tables (as libebur128 derives them for any rate).
  std::vector<Biquad> k;
  {
    const double f0 = 1681.974450955533, gainDb = 3.999843853973347, q = 0.7071752369554196;
    const double kk = std::tan(kPi * f0 / fs);
    const double vh = std::pow(10.0, gainDb / 20.0);
    const double vb = std::pow(vh, 0.4996667741545416);
    const double a0 = 1.0 + kk / q + kk * kk;
    k.push_back({(vh + vb * kk / q + kk * kk) / a0, 2.0 * (kk * kk - vh) / a0, (vh - vb * kk / q + kk * kk) / a0,
                 2.0 * (kk * kk - 1.0) / a0, (1.0 - kk / q + kk * kk) / a0});
  }
  {
    const double f0 = 38.13547087602444, q = 0.5003270373238773;
    const double kk = std::tan(kPi * f0 / fs);
    const double a0 = 1.0 + kk / q + kk * kk;
    k.push_back({1.0, -2.0, 1.0, 2.0 * (kk * kk - 1.0) / a0, (1.0 - kk / q + kk * kk) / a0});
  }
  return k;
}

std::optional<double> integratedLoudness(const std::vector<float>& x, int rate) {
  if (x.empty()) return std::nullopt;
  std::vector<float> y(x);
  filter(kWeighting(rate), y);
  // Mean squares of 400 ms blocks every 100 ms (75% overlap), from running sums of the squares.
  const auto block = std::min(y.size(), static_cast<std::size_t>(std::lround(0.4 * sampleRate(rate))));
  const auto hop = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(0.1 * sampleRate(rate))));
  std::vector<double> sums(y.size() + 1, 0.0);
  for (std::size_t i = 0; i < y.size(); ++i) sums[i + 1] = sums[i] + static_cast<double>(y[i]) * y[i];
  std::vector<double> z;
  for (std::size_t start = 0; start + block <= y.size(); start += hop) {
    z.push_back((sums[start + block] - sums[start]) / static_cast<double>(block));
  }
  const auto loudness = [](double meanSquare) { return -0.691 + 10.0 * std::log10(meanSquare); };
  const auto gatedMean = [&](double gate) {
    double sum = 0.0;
    std::size_t count = 0;
    for (double v : z) {
      if (v > 0.0 && loudness(v) > gate) {
        sum += v;
        ++count;
      }
    }
    return count > 0 ? std::optional<double>(sum / static_cast<double>(count)) : std::nullopt;
  };
  const std::optional<double> absolute = gatedMean(-70.0);
  if (!absolute) return std::nullopt;
  const std::optional<double> relative = gatedMean(std::max(-70.0, loudness(*absolute) - 10.0));
  return loudness(relative.value_or(*absolute));
}

LoudnessNormalisation normaliseLoudness(std::vector<float>& x, double target, double ceiling, int rate) {
  LoudnessNormalisation n;
  n.target = target;
  float peak = 0.0f;
  for (float v : x) peak = std::max(peak, std::abs(v));
  if (!(peak > 0.0f)) return n;
  // A record's units are not full scale (a ringing bed's vz of 1e-4 sqrt(gd) would sit below the absolute
  // gate): the clip is measured with its peak at the ceiling, the loudest it can be played.
  const std::vector<float> original(x);
  const double unit = ceiling / peak;
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(original[i] * unit);
  n.atCeiling = integratedLoudness(x, rate);
  if (!n.atCeiling) {
    x = original;
    return n;
  }
  // The gates depend on the level (a block below -70 LUFS at one gain may pass at another), so the gain is
  // corrected on the clip as scaled until it lands within 0.01 LU (twice or three times).
  double gain = unit * std::pow(10.0, (target - *n.atCeiling) / 20.0);
  for (int pass = 0; pass < 8; ++pass) {
    if (gain * peak > ceiling) {
      gain = unit;
      n.peakLimited = true;
    }
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(original[i] * gain);
    n.after = integratedLoudness(x, rate);
    if (n.peakLimited || !n.after || std::abs(*n.after - target) < 0.01) break;
    gain *= std::pow(10.0, (target - *n.after) / 20.0);
  }
  n.gainDb = 20.0 * std::log10(gain);
  n.peak = gain * peak;
  return n;
}

}  // namespace booming::sound

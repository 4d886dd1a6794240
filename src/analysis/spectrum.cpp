#include "analysis/spectrum.hpp"

#include <numbers>
#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/units.hpp"

namespace booming::analysis {

namespace {

using core::kPi;

// One FFTW real-to-complex plan and its buffers; FFTW's planner is not thread-safe, so plans are made
// by the caller's thread only.
class RealFft {
 public:
  explicit RealFft(std::size_t n)
      : m_n(n),
        m_in(fftw_alloc_real(n)),
        m_out(fftw_alloc_complex(n / 2 + 1)),
        m_plan(fftw_plan_dft_r2c_1d(static_cast<int>(n), m_in, m_out, FFTW_ESTIMATE)) {
    if (!m_in || !m_out || !m_plan) throw std::runtime_error("FFTW: planning a transform of " + std::to_string(n) + " failed");
  }
  ~RealFft() {
    if (m_plan) fftw_destroy_plan(m_plan);
    fftw_free(m_in);
    fftw_free(m_out);
  }
  RealFft(const RealFft&) = delete;
  RealFft& operator=(const RealFft&) = delete;
  double* input() { return m_in; }
  std::complex<double> output(std::size_t k) const { return {m_out[k][0], m_out[k][1]}; }
  void run() { fftw_execute(m_plan); }
  std::size_t size() const { return m_n; }

 private:
  std::size_t m_n;
  double* m_in;
  fftw_complex* m_out;
  fftw_plan m_plan;
};

std::vector<double> hann(std::size_t n) {
  std::vector<double> w(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = 0.5 - 0.5 * std::cos(2.0 * kPi * static_cast<double>(i) / static_cast<double>(n));
  return w;
}

// Copies x[start, start + n) into the FFT input, linearly detrended (unless told not to) and windowed.
void load(RealFft& fft, const std::vector<double>& x, std::size_t start, const std::vector<double>& window,
          Detrend detrend = Detrend::Linear) {
  const std::size_t n = fft.size();
  if (detrend == Detrend::None) {
    for (std::size_t i = 0; i < n; ++i) fft.input()[i] = x[start + i] * window[i];
    return;
  }
  double st = 0.0, sx = 0.0, stt = 0.0, stx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    st += t;
    sx += x[start + i];
    stt += t * t;
    stx += t * x[start + i];
  }
  const double dn = static_cast<double>(n);
  const double slope = (dn * stx - st * sx) / (dn * stt - st * st);
  const double offset = (sx - slope * st) / dn;
  for (std::size_t i = 0; i < n; ++i) {
    fft.input()[i] = (x[start + i] - offset - slope * static_cast<double>(i)) * window[i];
  }
}

void checkArguments(std::size_t samples, double dt, std::size_t segmentLength) {
  if (!(dt > 0.0)) throw std::invalid_argument("spectrum: the sample interval must be positive");
  if (segmentLength < 8 || segmentLength > samples) {
    throw std::invalid_argument("spectrum: a segment of " + std::to_string(segmentLength) + " samples does not fit " +
                                std::to_string(samples) + " samples (it needs 8 <= segment <= samples)");
  }
}

template <typename Visit>
std::size_t forEachSegment(std::size_t samples, std::size_t n, Visit visit) {
  std::size_t count = 0;
  for (std::size_t start = 0; start + n <= samples; start += n / 2) {
    visit(start);
    ++count;
  }
  return count;
}

}  // namespace

std::size_t segmentLengthFor(std::size_t samples, std::size_t segments) {
  // k half-overlapping segments of n samples span (k + 1) n / 2 samples.
  const double longest = 2.0 * static_cast<double>(samples) / static_cast<double>(segments + 1);
  std::size_t n = 8;
  while (static_cast<double>(2 * n) <= longest) n *= 2;
  return n;
}

Spectrum welch(const std::vector<double>& x, double dt, std::size_t n) { return welch(x, dt, n, Detrend::Linear); }

Spectrum welch(const std::vector<double>& x, double dt, std::size_t n, Detrend detrend) {
  checkArguments(x.size(), dt, n);
  RealFft fft(n);
  const std::vector<double> window = hann(n);
  double windowPower = 0.0;
  for (double w : window) windowPower += w * w;
  Spectrum s;
  s.power.assign(n / 2 + 1, 0.0);
  s.segments = forEachSegment(x.size(), n, [&](std::size_t start) {
    load(fft, x, start, window, detrend);
    fft.run();
    for (std::size_t k = 0; k <= n / 2; ++k) s.power[k] += std::norm(fft.output(k));
  });
  // One-sided density: |X|^2 dt / sum(w^2), doubled except at 0 and Nyquist.
  const double scale = dt / (windowPower * static_cast<double>(s.segments));
  s.frequency.resize(n / 2 + 1);
  s.resolution = 1.0 / (static_cast<double>(n) * dt);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    s.power[k] *= scale * ((k == 0 || 2 * k == n) ? 1.0 : 2.0);
    s.frequency[k] = static_cast<double>(k) * s.resolution;
  }
  return s;
}

Spectrogram spectrogram(const std::vector<double>& x, double dt, std::size_t n, std::size_t hop) {
  checkArguments(x.size(), dt, n);
  if (hop == 0) throw std::invalid_argument("spectrogram: the hop between segments must be at least one sample");
  RealFft fft(n);
  const std::vector<double> window = hann(n);
  double windowPower = 0.0;
  for (double w : window) windowPower += w * w;
  Spectrogram g;
  g.resolution = 1.0 / (static_cast<double>(n) * dt);
  for (std::size_t k = 0; k <= n / 2; ++k) g.frequency.push_back(static_cast<double>(k) * g.resolution);
  const double scale = dt / windowPower;
  for (std::size_t start = 0; start + n <= x.size(); start += hop) {
    load(fft, x, start, window);
    fft.run();
    g.time.push_back((static_cast<double>(start) + 0.5 * static_cast<double>(n - 1)) * dt);
    for (std::size_t k = 0; k <= n / 2; ++k) {
      g.power.push_back(std::norm(fft.output(k)) * scale * ((k == 0 || 2 * k == n) ? 1.0 : 2.0));
    }
  }
  return g;
}

double CrossSpectrum::coherence(std::size_t k) const {
  const double d = xx[k] * yy[k];
  return d > 0.0 ? std::norm(xy[k]) / d : 0.0;
}

CrossSpectrum crossSpectrum(const std::vector<double>& x, const std::vector<double>& y, double dt, std::size_t n) {
  if (x.size() != y.size()) throw std::invalid_argument("cross spectrum: the two series differ in length");
  checkArguments(x.size(), dt, n);
  RealFft fx(n);
  RealFft fy(n);
  const std::vector<double> window = hann(n);
  double windowPower = 0.0;
  for (double w : window) windowPower += w * w;
  CrossSpectrum c;
  c.xx.assign(n / 2 + 1, 0.0);
  c.yy.assign(n / 2 + 1, 0.0);
  c.xy.assign(n / 2 + 1, {0.0, 0.0});
  const std::size_t segments = forEachSegment(x.size(), n, [&](std::size_t start) {
    load(fx, x, start, window);
    load(fy, y, start, window);
    fx.run();
    fy.run();
    for (std::size_t k = 0; k <= n / 2; ++k) {
      const auto a = fx.output(k);
      const auto b = fy.output(k);
      c.xx[k] += std::norm(a);
      c.yy[k] += std::norm(b);
      c.xy[k] += a * std::conj(b);
    }
  });
  const double scale = dt / (windowPower * static_cast<double>(segments));
  c.frequency.resize(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    const double f = scale * ((k == 0 || 2 * k == n) ? 1.0 : 2.0);
    c.xx[k] *= f;
    c.yy[k] *= f;
    c.xy[k] *= f;
    c.frequency[k] = static_cast<double>(k) / (static_cast<double>(n) * dt);
  }
  return c;
}

SinusoidFit fitSinusoid(const std::vector<double>& x, double dt, double frequency) {
  if (x.size() < 8) throw std::invalid_argument("sinusoid fit: fewer than 8 samples");
  // Normal equations of the four basis functions (cos, sin, 1, t), t centred for conditioning.
  const double w = 2.0 * kPi * frequency;
  const double mid = 0.5 * dt * static_cast<double>(x.size() - 1);
  double m[4][4] = {{0}};
  double r[4] = {0};
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = dt * static_cast<double>(i);
    const double basis[4] = {std::cos(w * t), std::sin(w * t), 1.0, t - mid};
    for (int a = 0; a < 4; ++a) {
      r[a] += basis[a] * x[i];
      for (int b = 0; b < 4; ++b) m[a][b] += basis[a] * basis[b];
    }
  }
  // Gaussian elimination with partial pivoting (4 x 4).
  int order[4] = {0, 1, 2, 3};
  for (int c = 0; c < 4; ++c) {
    int best = c;
    for (int k = c + 1; k < 4; ++k) {
      if (std::abs(m[k][c]) > std::abs(m[best][c])) best = k;
    }
    std::swap(m[c], m[best]);
    std::swap(r[c], r[best]);
    std::swap(order[c], order[best]);
    if (std::abs(m[c][c]) < 1e-300) throw std::invalid_argument("sinusoid fit: singular (frequency 0 or Nyquist?)");
    for (int k = c + 1; k < 4; ++k) {
      const double f = m[k][c] / m[c][c];
      for (int b = c; b < 4; ++b) m[k][b] -= f * m[c][b];
      r[k] -= f * r[c];
    }
  }
  double coef[4];
  for (int c = 3; c >= 0; --c) {
    double v = r[c];
    for (int b = c + 1; b < 4; ++b) v -= m[c][b] * coef[b];
    coef[c] = v / m[c][c];
  }
  SinusoidFit fit;
  fit.amplitude = std::hypot(coef[0], coef[1]);
  fit.phase = std::atan2(-coef[1], coef[0]);
  double sum = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = dt * static_cast<double>(i);
    const double e = x[i] - (coef[0] * std::cos(w * t) + coef[1] * std::sin(w * t) + coef[2] + coef[3] * (t - mid));
    sum += e * e;
  }
  fit.residual = std::sqrt(sum / static_cast<double>(x.size()));
  return fit;
}

double bandRms(const Spectrum& s, double fmin, double fmax) {
  double sum = 0.0;
  for (std::size_t k = 0; k < s.frequency.size(); ++k) {
    if (s.frequency[k] >= fmin && s.frequency[k] <= fmax) sum += s.power[k] * s.resolution;
  }
  return std::sqrt(sum);
}

double powerShare(const Spectrum& s, double fmin, double fmax) {
  double inside = 0.0, total = 0.0;
  for (std::size_t k = 0; k < s.frequency.size(); ++k) {
    total += s.power[k];
    if (s.frequency[k] >= fmin && s.frequency[k] < fmax) inside += s.power[k];
  }
  return total > 0.0 ? inside / total : 0.0;
}

PeakEstimate estimatePeak(const std::vector<double>& x, double dt, double fmin, double fmax, std::size_t pieces) {
  PeakEstimate e;
  e.frequency = refinedPeakFrequency(x, dt, fmin, fmax);
  const std::size_t length = x.size() / std::max<std::size_t>(pieces, 2);
  std::vector<double> found;
  for (std::size_t p = 0; length >= 64 && p + 1 <= x.size() / length && p < pieces; ++p) {
    const std::vector<double> part(x.begin() + static_cast<std::ptrdiff_t>(p * length),
                                   x.begin() + static_cast<std::ptrdiff_t>((p + 1) * length));
    try {
      found.push_back(refinedPeakFrequency(part, dt, std::max(fmin, 0.7 * e.frequency), std::min(fmax, 1.3 * e.frequency)));
    } catch (const std::invalid_argument&) {
      // a piece too short for the band: it gives no estimate
    }
  }
  e.pieces = found.size();
  if (found.size() >= 2) {
    double mean = 0.0, var = 0.0;
    for (double f : found) mean += f;
    mean /= static_cast<double>(found.size());
    for (double f : found) var += (f - mean) * (f - mean);
    var /= static_cast<double>(found.size() - 1);
    e.uncertainty = std::sqrt(var / static_cast<double>(found.size()));
  }
  return e;
}

std::vector<double> coherence(const std::vector<double>& x, const std::vector<double>& y, double dt, std::size_t n) {
  const CrossSpectrum c = crossSpectrum(x, y, dt, n);
  std::vector<double> out(c.xx.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = c.coherence(k);
  return out;
}

double refinedPeakFrequency(const std::vector<double>& x, double dt, double fmin, double fmax, std::size_t padding) {
  checkArguments(x.size(), dt, x.size());
  const std::size_t n = x.size();
  const std::size_t padded = n * std::max<std::size_t>(padding, 1);
  RealFft fft(padded);
  std::vector<double> window = hann(n);
  std::vector<double> copy(x);
  RealFft unpadded(n);  // only for its input buffer's detrending helper
  load(unpadded, copy, 0, window);
  std::fill(fft.input(), fft.input() + padded, 0.0);
  std::copy(unpadded.input(), unpadded.input() + n, fft.input());
  fft.run();
  const double resolution = 1.0 / (static_cast<double>(padded) * dt);
  double best = -1.0;
  std::size_t at = 0;
  for (std::size_t k = 1; k <= padded / 2; ++k) {
    const double f = static_cast<double>(k) * resolution;
    if (f < fmin || f > fmax) continue;
    const double p = std::norm(fft.output(k));
    if (p > best) {
      best = p;
      at = k;
    }
  }
  if (best < 0.0) throw std::invalid_argument("spectrum: no frequency in the band");
  // Between grid points: the vertex of the parabola through the log powers of the maximum and its
  // neighbours (the padded Hann peak is close to a Gaussian, so this is nearly exact).
  double offset = 0.0;
  if (at > 1 && at < padded / 2) {
    const double l = std::log(std::norm(fft.output(at - 1)) + 1e-300), c = std::log(best + 1e-300),
                 r = std::log(std::norm(fft.output(at + 1)) + 1e-300);
    const double curvature = l - 2.0 * c + r;
    if (curvature < 0.0) offset = std::clamp(0.5 * (l - r) / curvature, -0.5, 0.5);
  }
  return (static_cast<double>(at) + offset) * resolution;
}

std::vector<double> peakTrack(const std::vector<double>& x, const std::vector<double>& time, const std::vector<double>& at,
                              double before, double after, double fmin, double fmax, double fallback) {
  std::vector<double> track(at.size(), fallback);
  if (time.size() < 2 || x.size() != time.size()) return track;
  const double dt = (time.back() - time.front()) / static_cast<double>(time.size() - 1);
  for (std::size_t k = 0; k < at.size(); ++k) {
    const auto from = static_cast<std::size_t>(std::lower_bound(time.begin(), time.end(), at[k] - before) - time.begin());
    const auto to = static_cast<std::size_t>(std::upper_bound(time.begin(), time.end(), at[k] + after) - time.begin());
    if (to < from + 64) continue;
    const std::vector<double> part(x.begin() + static_cast<std::ptrdiff_t>(from), x.begin() + static_cast<std::ptrdiff_t>(to));
    track[k] = refinedPeakFrequency(part, dt, fmin, fmax);
  }
  return track;
}

Peak findPeak(const Spectrum& s, double fmin, double fmax) {
  Peak p;
  bool found = false;
  for (std::size_t k = 1; k < s.power.size(); ++k) {
    if (s.frequency[k] < fmin || s.frequency[k] > fmax) continue;
    if (!found || s.power[k] > p.power) {
      p.index = k;
      p.power = s.power[k];
      p.frequency = s.frequency[k];
      found = true;
    }
  }
  if (!found) {
    throw std::invalid_argument("spectrum: no frequency bin between " + std::to_string(fmin) + " and " +
                                std::to_string(fmax) + " (longer series or finer sampling needed)");
  }
  std::vector<double> around;
  for (std::size_t k = 1; k < s.power.size(); ++k) {
    const double f = s.frequency[k];
    if (f >= 0.5 * p.frequency && f <= 2.0 * p.frequency && std::abs(f - p.frequency) >= 0.2 * p.frequency) {
      around.push_back(s.power[k]);
    }
  }
  if (!around.empty()) {
    std::nth_element(around.begin(), around.begin() + static_cast<std::ptrdiff_t>(around.size() / 2), around.end());
    p.background = around[around.size() / 2];
  }
  p.ratio = p.background > 0.0 ? p.power / p.background : 0.0;
  return p;
}

}  // namespace booming::analysis

#include "core/observables.hpp"

#include <algorithm>
#include <cmath>

#include "core/particles.hpp"

namespace booming::core {

BedObserver::BedObserver(const Particles& p, double layerWidth) : m_width(layerWidth) {
  std::vector<double> heights;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.fixed[i]) heights.push_back(p.z[i]);
  }
  if (!heights.empty()) {
    const std::size_t k = static_cast<std::size_t>(0.99 * static_cast<double>(heights.size() - 1));
    std::nth_element(heights.begin(), heights.begin() + static_cast<std::ptrdiff_t>(k), heights.end());
    m_surface = heights[k];
    const double top = *std::max_element(heights.begin(), heights.end());
    m_bins = static_cast<std::size_t>(std::ceil((std::max(top, 0.0) + 2.0) / m_width));
  }
  m_topFrom = m_surface - 1.0;
  m_sum.vzLayers.assign(m_bins, 0.0);
  m_sum.vxLayers.assign(m_bins, 0.0);
  m_binSum.assign(m_bins, 0.0);
  m_binVx.assign(m_bins, 0.0);
  m_binCount.assign(m_bins, 0.0);
}

BedObserver::BedObserver(std::size_t layers, double layerWidth, double surface)
    : m_width(layerWidth), m_bins(layers), m_surface(surface), m_topFrom(surface - 1.0) {
  m_sum.vzLayers.assign(m_bins, 0.0);
  m_sum.vxLayers.assign(m_bins, 0.0);
  m_binSum.assign(m_bins, 0.0);
  m_binVx.assign(m_bins, 0.0);
  m_binCount.assign(m_bins, 0.0);
}

void BedObserver::accumulate(const Particles& p, int threads) {
  // Sums over fixed chunks of grains (in parallel), then over the chunks in order: the same rounding
  // whatever the thread count.
  constexpr std::size_t kChunk = 2048;
  constexpr std::size_t kFields = 10;  // ke, rot, vz, vzTop, top, mz, m, vx, n, (pad)
  const std::size_t n = p.size();
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  m_partial.assign(chunks * kFields, 0.0);
  m_partialBins.assign(chunks * 3 * m_bins, 0.0);
  const double invWidth = 1.0 / m_width;
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads)) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    double ke = 0.0, rot = 0.0, vz = 0.0, vzTop = 0.0, top = 0.0, mz = 0.0, m = 0.0, vx = 0.0, count = 0.0;
    double* binSum = m_partialBins.data() + c * 3 * m_bins;
    double* binCount = binSum + m_bins;
    double* binVx = binCount + m_bins;
    const std::size_t end = std::min(n, (c + 1) * kChunk);
    for (std::size_t i = c * kChunk; i < end; ++i) {
      if (p.fixed[i]) continue;
      const double mass = p.mass[i];
      ke += 0.5 * mass * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
      rot += 0.5 * kInertiaFactor * mass * p.radius[i] * p.radius[i] *
             (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
      vz += p.vz[i];
      vx += p.vx[i];
      mz += mass * p.z[i];
      m += mass;
      count += 1.0;
      if (p.z[i] >= m_topFrom) {
        vzTop += p.vz[i];
        top += 1.0;
      }
      if (m_bins > 0) {
        const double b = std::floor(p.z[i] * invWidth);
        const std::size_t bin = b < 0.0 ? 0 : std::min(m_bins - 1, static_cast<std::size_t>(b));
        binSum[bin] += p.vz[i];
        binCount[bin] += 1.0;
        binVx[bin] += p.vx[i];
      }
    }
    double* out = m_partial.data() + c * kFields;
    out[0] = ke; out[1] = rot; out[2] = vz; out[3] = vzTop; out[4] = top; out[5] = mz; out[6] = m; out[7] = vx;
    out[8] = count;
  }
  double total[kFields] = {0.0};
  std::fill(m_binSum.begin(), m_binSum.end(), 0.0);
  std::fill(m_binCount.begin(), m_binCount.end(), 0.0);
  std::fill(m_binVx.begin(), m_binVx.end(), 0.0);
  for (std::size_t c = 0; c < chunks; ++c) {
    for (std::size_t f = 0; f < kFields; ++f) total[f] += m_partial[c * kFields + f];
    for (std::size_t b = 0; b < m_bins; ++b) {
      m_binSum[b] += m_partialBins[c * 3 * m_bins + b];
      m_binCount[b] += m_partialBins[c * 3 * m_bins + m_bins + b];
      m_binVx[b] += m_partialBins[c * 3 * m_bins + 2 * m_bins + b];
    }
  }
  const double count = total[8];
  if (count == 0.0) return;
  m_sum.keTranslational += total[0] / count;
  m_sum.keRotational += total[1] / count;
  m_sum.vzBed += total[2] / count;
  m_sum.vxBed += total[7] / count;
  m_sum.zCom += total[5] / total[6];
  m_sum.vzTop += total[4] > 0.0 ? total[3] / total[4] : 0.0;
  for (std::size_t b = 0; b < m_bins; ++b) {
    m_sum.vzLayers[b] += m_binCount[b] > 0.0 ? m_binSum[b] / m_binCount[b] : 0.0;
    m_sum.vxLayers[b] += m_binCount[b] > 0.0 ? m_binVx[b] / m_binCount[b] : 0.0;
  }
  ++m_steps;
}

BedSample BedObserver::take() {
  BedSample out = m_sum;
  const double scale = m_steps > 0 ? 1.0 / static_cast<double>(m_steps) : 0.0;
  out.keTranslational *= scale;
  out.keRotational *= scale;
  out.vzBed *= scale;
  out.vzTop *= scale;
  out.zCom *= scale;
  out.vxBed *= scale;
  for (double& v : out.vzLayers) v *= scale;
  for (double& v : out.vxLayers) v *= scale;
  m_sum = BedSample{};
  m_sum.vzLayers.assign(m_bins, 0.0);
  m_sum.vxLayers.assign(m_bins, 0.0);
  m_steps = 0;
  return out;
}

}  // namespace booming::core

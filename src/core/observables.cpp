#include "core/observables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/particles.hpp"
#include "core/units.hpp"

namespace booming::core {

namespace {
using Row = double __attribute__((vector_size(32)));  // four doubles added in one AVX operation
}  // namespace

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
  resetSums();
}

void BedObserver::resetSums() {
  m_sum = BedSample{};
  m_sum.vzLayers.assign(m_bins, 0.0);
  m_sum.vxLayers.assign(m_bins, 0.0);
  m_sum.phiLayers.assign(m_bins, 0.0);
  m_sum.temperatureLayers.assign(m_bins, 0.0);
  for (auto* v : {&m_sum.stressXxLayers, &m_sum.stressYyLayers, &m_sum.stressZzLayers, &m_sum.stressXzLayers}) v->assign(m_bins, 0.0);
  m_bin.assign(kBinFields * m_bins, 0.0);
  // Each chunk keeps its own bins (2 x kBinFields doubles, 320 bytes, per bin, whatever its grains): chunks of at
  // least kGrainsPerBin grains per bin keep that scratch at 20 bytes a grain of a full chunk (40 at most, the last
  // chunk nearly empty) however tall the bed, where a 580-layer bed of 128,000 grains in chunks of 2048 kept 12 MB
  // of it (94 bytes a grain, growing as N^2); its clearing and reduction stay a small part of the grains' own work.
  // Beds up to 128 bins keep chunks of kMinChunk (and their bits).
  m_chunk = std::max(kMinChunk, kGrainsPerBin * m_bins);
}

std::size_t BedObserver::scratchBytes() const {
  return m_partial.capacity() * sizeof(double) + m_partialBins.capacity() * sizeof(double) +
         m_rowScratch.capacity() * sizeof(double) + m_binOf.capacity() * sizeof(std::int32_t);
}

BedObserver::BedObserver(std::size_t layers, double layerWidth, double surface)
    : m_width(layerWidth), m_bins(layers), m_surface(surface), m_topFrom(surface - 1.0) {
  resetSums();
}

std::int64_t observerStride(double stepsPerCollision, std::int64_t sampleSteps) {
  const auto byCollision = static_cast<std::int64_t>(std::floor(stepsPerCollision / 10.0));
  return std::max<std::int64_t>(1, std::min(byCollision, sampleSteps / 8));
}

void BedObserver::setStride(std::int64_t steps) {
  const auto stride = static_cast<double>(std::max<std::int64_t>(1, steps));
  m_profileEvery = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(kProfileSteps / stride)));
  m_stressEvery = m_profileEvery * std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(
                                       kStressSteps / (stride * static_cast<double>(m_profileEvery)))));
}

void BedObserver::accumulate(const Engine& engine) {
  const bool stress = m_steps % m_stressEvery == 0;
  if (stress) engine.contactForces(m_contacts);
  accumulate(engine.particles(), engine.config().threads, stress ? &m_contacts : nullptr);
}

// Each contact's f (x) d, shared among the bins its centre-to-centre segment crosses by the share of its height
// in each (a horizontal segment: all in its bin). Summed in contact order, the same for any thread count.
void BedObserver::addContactStress(const std::vector<ContactForce>& contacts, const Particles& p) {
  const std::size_t bins = m_bins;
  double* xx = m_bin.data() + 16 * bins;
  double* yy = xx + bins;
  double* zz = yy + bins;
  double* xz = zz + bins;
  const double invWidth = 1.0 / m_width;
  for (const ContactForce& c : contacts) {
    const double dz = c.separation[2];
    const double top = p.z[c.i], bottom = top - dz;
    const double lo = std::min(top, bottom), hi = std::max(top, bottom);
    const double sxx = c.force[0] * c.separation[0], syy = c.force[1] * c.separation[1];
    const double szz = c.force[2] * dz, sxz = c.force[0] * dz;
    const auto first = static_cast<std::ptrdiff_t>(std::floor(lo * invWidth));
    const auto last = static_cast<std::ptrdiff_t>(std::floor(hi * invWidth));
    for (std::ptrdiff_t b = std::max<std::ptrdiff_t>(first, 0); b <= last && b < static_cast<std::ptrdiff_t>(bins); ++b) {
      const double share = hi > lo ? (std::min(hi, static_cast<double>(b + 1) * m_width) -
                                      std::max(lo, static_cast<double>(b) * m_width)) / (hi - lo)
                                   : 1.0;
      if (share <= 0.0) continue;
      const auto k = static_cast<std::size_t>(b);
      xx[k] += share * sxx;
      yy[k] += share * syy;
      zz[k] += share * szz;
      xz[k] += share * sxz;
    }
  }
}

// Chunk c's sums (grains [c m_chunk, (c + 1) m_chunk)): the bed's totals into m_partial, the bins' into
// m_partialBins (the profiles' fields only when `profiles`). Every step pays for the totals and the three
// per-step bins (vz, n, vx), so they take one vectorised pass over the chunk (a mobile weight instead of a
// branch, each grain's bin kept) and a scatter into two interleaved copies of those bins (neighbouring grains
// often share a bin: two copies halve the chain of additions that wait on each other through memory).
void BedObserver::sumChunk(const Particles& p, std::size_t c, bool profiles) {
  const std::size_t n = p.size();
  const double invWidth = 1.0 / m_width;
  const std::size_t bins = m_bins;
  const std::size_t begin = c * m_chunk, end = std::min(n, (c + 1) * m_chunk);
  const double* __restrict vx = p.vx.data();
  const double* __restrict vy = p.vy.data();
  const double* __restrict vz = p.vz.data();
  const double* __restrict wx = p.wx.data();
  const double* __restrict wy = p.wy.data();
  const double* __restrict wz = p.wz.data();
  const double* __restrict z = p.z.data();
  const double* __restrict mass = p.mass.data();
  const double* __restrict radius = p.radius.data();
  const std::uint8_t* __restrict fixed = p.fixed.data();
  std::int32_t* __restrict key = m_binOf.data() + begin;
  const double topFrom = m_topFrom;
  const double lastBin = bins > 0 ? static_cast<double>(bins - 1) : 0.0;
  double ke = 0.0, rot = 0.0, sumVz = 0.0, vzTop = 0.0, top = 0.0, mz = 0.0, m = 0.0, sumVx = 0.0, count = 0.0;
#pragma omp simd reduction(+ : ke, rot, sumVz, vzTop, top, mz, m, sumVx, count)
  for (std::size_t i = begin; i < end; ++i) {
    const double w = fixed[i] ? 0.0 : 1.0;
    const double mi = w * mass[i];
    ke += mi * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
    rot += mi * radius[i] * radius[i] * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]);
    sumVz += w * vz[i];
    sumVx += w * vx[i];
    mz += mi * z[i];
    m += mi;
    count += w;
    const double t = z[i] >= topFrom ? w : 0.0;
    vzTop += t * vz[i];
    top += t;
    // max(0, NaN) is 0: a grain whose height is not a number lands in the lowest bin (the watchdog stops it).
    key[i - begin] = static_cast<std::int32_t>(std::min(lastBin, std::max(0.0, std::floor(z[i] * invWidth))));
  }
  double* bin = m_partialBins.data() + c * kBinFields * bins;  // field f of bin b at bin[f * bins + b]
  if (bins > 0) {
    // Each grain adds (vz, 1, vx, 0) to its bin's row of four in one vector addition; even and odd grains into
    // two copies of the rows, summed and spread into the fields 0, 1, 2 at the end.
    Row* __restrict rowsA = reinterpret_cast<Row*>(m_rowScratch.data() + c * kRowDoubles * bins);
    Row* __restrict rowsB = rowsA + bins;
    std::fill_n(rowsA, 2 * bins, Row{0.0, 0.0, 0.0, 0.0});
    std::size_t i = begin;
    for (; i + 1 < end; i += 2) {
      const double wa = fixed[i] ? 0.0 : 1.0, wb = fixed[i + 1] ? 0.0 : 1.0;
      rowsA[key[i - begin]] += Row{wa * vz[i], wa, wa * vx[i], 0.0};
      rowsB[key[i + 1 - begin]] += Row{wb * vz[i + 1], wb, wb * vx[i + 1], 0.0};
    }
    if (i < end) {
      const double wa = fixed[i] ? 0.0 : 1.0;
      rowsA[key[i - begin]] += Row{wa * vz[i], wa, wa * vx[i], 0.0};
    }
    for (std::size_t k = 0; k < bins; ++k) {
      const Row r = rowsA[k] + rowsB[k];
      bin[k] = r[0];
      bin[bins + k] = r[1];
      bin[2 * bins + k] = r[2];
    }
    if (profiles) sumProfiles(p, c);
  }
  double* out = m_partial.data() + c * kFields;
  out[0] = 0.5 * ke; out[1] = 0.5 * kInertiaFactor * rot; out[2] = sumVz; out[3] = vzTop; out[4] = top; out[5] = mz;
  out[6] = m; out[7] = sumVx; out[8] = count;
}

// The profiles' fields of chunk c (every m_profileEvery-th observation): each grain's volume in the bins it
// spans, and the mobile grains' velocity moments and momenta in their own bin (kept by sumChunk).
void BedObserver::sumProfiles(const Particles& p, std::size_t c) {
  const std::size_t n = p.size();
  const double invWidth = 1.0 / m_width;
  const std::size_t bins = m_bins;
  const std::size_t begin = c * m_chunk, end = std::min(n, (c + 1) * m_chunk);
  double* bin = m_partialBins.data() + c * kBinFields * bins;
  // The mobile grains' twelve moments in their bin's three rows of four (fields 3-6, 8-11, 12-15), one vector
  // addition each.
  Row* __restrict rows = reinterpret_cast<Row*>(m_rowScratch.data() + c * kRowDoubles * bins) + 2 * bins;
  std::fill_n(rows, 3 * bins, Row{0.0, 0.0, 0.0, 0.0});
  for (std::size_t i = begin; i < end; ++i) {
    // The grain's volume in each bin it spans: pi (r^2 u - u^3 / 3) between the bin's faces, u = z' - z.
    const double r = p.radius[i];
    const auto lo = static_cast<std::ptrdiff_t>(std::floor((p.z[i] - r) * invWidth));
    const auto hi = static_cast<std::ptrdiff_t>(std::floor((p.z[i] + r) * invWidth));
    for (std::ptrdiff_t b = std::max<std::ptrdiff_t>(lo, 0); b <= hi && b < static_cast<std::ptrdiff_t>(bins); ++b) {
      const double u0 = std::max(static_cast<double>(b) * m_width - p.z[i], -r);
      const double u1 = std::min(static_cast<double>(b + 1) * m_width - p.z[i], r);
      if (u1 > u0) bin[7 * bins + static_cast<std::size_t>(b)] += kPi * (r * r * (u1 - u0) - (u1 * u1 * u1 - u0 * u0 * u0) / 3.0);
    }
    if (p.fixed[i]) continue;
    const double m = p.mass[i], vx = p.vx[i], vy = p.vy[i], vz = p.vz[i];
    Row* row = rows + 3 * static_cast<std::size_t>(m_binOf[i]);
    row[0] += Row{vy, vx * vx, vy * vy, vz * vz};
    row[1] += Row{m, m * vx, m * vy, m * vz};
    row[2] += Row{m * vx * vx, m * vy * vy, m * vz * vz, m * vx * vz};
  }
  for (std::size_t k = 0; k < bins; ++k) {
    for (std::size_t f = 0; f < 4; ++f) {
      bin[(3 + f) * bins + k] = rows[3 * k][f];
      bin[(8 + f) * bins + k] = rows[3 * k + 1][f];
      bin[(12 + f) * bins + k] = rows[3 * k + 2][f];
    }
  }
}

// The bins' averages of this step added to the sample's sums: mean vz and vx, and on the steps that take them
// the temperature, the solid fraction and the stress.
void BedObserver::addLayers(bool profiles, bool stress) {
  const std::size_t bins = m_bins;
  const double binVolume = m_area * m_width;
  for (std::size_t b = 0; b < bins; ++b) {
    const double nb = m_bin[bins + b];
    if (nb > 0.0) {
      const double mx = m_bin[2 * bins + b] / nb, my = m_bin[3 * bins + b] / nb, mvz = m_bin[b] / nb;
      m_sum.vzLayers[b] += mvz;
      m_sum.vxLayers[b] += mx;
      if (profiles && nb > 1.0) {
        const double variance = m_bin[4 * bins + b] / nb - mx * mx + m_bin[5 * bins + b] / nb - my * my +
                                m_bin[6 * bins + b] / nb - mvz * mvz;
        m_sum.temperatureLayers[b] += std::max(0.0, variance) / 3.0;
      }
    }
    if (profiles) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      m_sum.phiLayers[b] += binVolume > 0.0 ? m_bin[7 * bins + b] / binVolume : nan;
    }
    if (stress) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      // The momentum flux about the bin's mass-weighted mean velocity: sum m u_a u_b = sum m v_a v_b - M V_a V_b.
      const double mass = m_bin[8 * bins + b];
      const double px = m_bin[9 * bins + b], py = m_bin[10 * bins + b], pz = m_bin[11 * bins + b];
      const double kxx = mass > 0.0 ? m_bin[12 * bins + b] - px * px / mass : 0.0;
      const double kyy = mass > 0.0 ? m_bin[13 * bins + b] - py * py / mass : 0.0;
      const double kzz = mass > 0.0 ? m_bin[14 * bins + b] - pz * pz / mass : 0.0;
      const double kxz = mass > 0.0 ? m_bin[15 * bins + b] - px * pz / mass : 0.0;
      const double inv = binVolume > 0.0 ? 1.0 / binVolume : nan;
      m_sum.stressXxLayers[b] += (m_bin[16 * bins + b] + kxx) * inv;
      m_sum.stressYyLayers[b] += (m_bin[17 * bins + b] + kyy) * inv;
      m_sum.stressZzLayers[b] += (m_bin[18 * bins + b] + kzz) * inv;
      m_sum.stressXzLayers[b] += (m_bin[19 * bins + b] + kxz) * inv;
    }
  }
}

void BedObserver::accumulate(const Particles& p, int threads, const std::vector<ContactForce>* contacts) {
  // Sums over fixed chunks of grains (in parallel), then over the chunks in order: the same rounding
  // whatever the thread count.
  const std::size_t n = p.size();
  const std::size_t chunks = (n + m_chunk - 1) / m_chunk;
  m_partial.assign(chunks * kFields, 0.0);
  // Between profile samples only the first three fields (vz, n, vx) are summed: only they are cleared and reduced.
  const bool profiles = m_steps % m_profileEvery == 0;
  const bool stress = m_steps % m_stressEvery == 0;
  const std::size_t fields = profiles ? kBinFields : 3;
  m_partialBins.resize(chunks * kBinFields * m_bins);
  m_binOf.resize(n);
  m_rowScratch.resize(chunks * kRowDoubles * m_bins);
  for (std::size_t c = 0; c < chunks; ++c) {
    std::fill_n(m_partialBins.begin() + static_cast<std::ptrdiff_t>(c * kBinFields * m_bins), fields * m_bins, 0.0);
  }
  const std::size_t bins = m_bins;
  // The solid fraction and the temperature change slowly: they are taken every m_profileEvery-th observation
  // (from the first of each sample on), the stress every m_stressEvery-th, which keeps the observer's cost per step
  // near what the velocities need.
#pragma omp parallel for schedule(static) num_threads(std::max(1, threads)) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) sumChunk(p, c, profiles);
  double total[kFields] = {0.0};
  std::fill_n(m_bin.begin(), fields * bins, 0.0);
  for (std::size_t c = 0; c < chunks; ++c) {
    for (std::size_t f = 0; f < kFields; ++f) total[f] += m_partial[c * kFields + f];
    for (std::size_t j = 0; j < fields * bins; ++j) m_bin[j] += m_partialBins[c * kBinFields * bins + j];
  }
  const double count = total[8];
  if (count == 0.0) return;
  if (stress && contacts && bins > 0) addContactStress(*contacts, p);
  m_sum.keTranslational += total[0] / count;
  m_sum.keRotational += total[1] / count;
  m_sum.vzBed += total[2] / count;
  m_sum.vxBed += total[7] / count;
  m_sum.zCom += total[5] / total[6];
  m_sum.vzTop += total[4] > 0.0 ? total[3] / total[4] : 0.0;
  addLayers(profiles, stress);
  if (profiles) ++m_profileSteps;
  if (stress) ++m_stressSteps;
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
  for (auto* layers : {&out.vzLayers, &out.vxLayers}) {
    for (double& v : *layers) v *= scale;
  }
  const double profileScale = m_profileSteps > 0 ? 1.0 / static_cast<double>(m_profileSteps) : 0.0;
  for (auto* layers : {&out.phiLayers, &out.temperatureLayers}) {
    for (double& v : *layers) v *= profileScale;
  }
  const double stressScale = m_stressSteps > 0 ? 1.0 / static_cast<double>(m_stressSteps) : 0.0;
  for (auto* layers : {&out.stressXxLayers, &out.stressYyLayers, &out.stressZzLayers, &out.stressXzLayers}) {
    for (double& v : *layers) v *= stressScale;
  }
  resetSums();
  m_steps = 0;
  m_profileSteps = 0;
  m_stressSteps = 0;
  return out;
}

}  // namespace booming::core

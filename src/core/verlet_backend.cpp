// The fast force backend: cell-binned half Verlet list, a near list of the listed pairs within 0.02 d of
// touching, a compact list of the pairs that touch, and a contact kernel that runs over contiguous
// structure-of-arrays buffers so that the compiler vectorises it (gather -> kernel -> scatter, no hardware
// gathers in the arithmetic).
//
// Work per step on LAMMPS's chute (skin 0.25): one distance test for each of the ~2.4 near pairs per grain
// (and, every ~7 steps, for each of the ~4.7 listed pairs); for each of the ~0.5 touching pairs per grain:
// the LAMMPS gran/hooke/history force (about 110 flops, 2 divisions, 2 square roots). Results do not depend
// on the thread count: every per-grain sum is accumulated in contact order.

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "core/contact_laws.hpp"
#include "core/engine.hpp"

namespace booming::core {

namespace {

// Periodic image of the second grain of a pair: offset = (ix lx, iy ly, iz lz) with ix, iy, iz in
// {-1, 0, 1}, stored as code = (ix + 1) * 9 + (iy + 1) * 3 + (iz + 1).
constexpr std::uint8_t imageCode(int ix, int iy, int iz) {
  return static_cast<std::uint8_t>((ix + 1) * 9 + (iy + 1) * 3 + (iz + 1));
}

// Resizes to n with an eighth of headroom instead of std::vector's doubling: contact counts drift by a few
// per cent from step to step, and doubling would hold up to twice the memory they need.
template <typename Vector>
void resizeWithHeadroom(Vector& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 8 + 64);
  v.resize(n);
}

// The near list's gap (see VerletBackend::scanList): 0.02 d, or a fifth of a smaller skin. On LAMMPS's chute
// (data.chute, skin 0.25) 2.4 listed pairs a grain lie within 0.02 d of touching (2.1 within 0.01, 2.8 within
// 0.05; 4.7 in the whole list), and the near list is rescanned every 7 steps (every 4 at 0.01): 0.01-0.02
// measured the fastest.
double nearGapFor(double skin) { return std::min(0.02, 0.2 * skin); }

// Splits [0, n) into `parts` contiguous ranges; range t is [bounds[t], bounds[t + 1]).
std::vector<std::size_t> evenSplit(std::size_t n, int parts) {
  std::vector<std::size_t> bounds(parts + 1);
  for (int t = 0; t <= parts; ++t) {
    bounds[t] = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(parts);
  }
  return bounds;
}

class VerletBackend final : public ForceBackend {
 public:
  VerletBackend(double skin, int threads) : m_skin(skin), m_threads(threads), m_nearGap(nearGapFor(skin)) {}
  void setThreads(int threads) override {
    m_threads = std::max(1, threads);
    m_nearValid = false;  // the near list is split by the list scan's threads
  }

  void compute(Particles& p, const Box& box, const ContactParams& contact, const Eigen::Vector3d& gravity,
               double dt, bool updateHistory, bool audit) override {
    const Displacement moved = largestDisplacement(p);
    if (!m_valid || moved.sinceList > listLimit()) {
      rebuild(p, box);
      m_nearValid = false;
    }
    if (!m_nearValid || moved.sinceNear > nearLimit()) {
      scanList(p);
    } else {
      scanNear(p);
    }
    m_audited = audit;
    if (m_audited) {
      dispatch<true>(p, contact, dt, updateHistory);
    } else {
      dispatch<false>(p, contact, dt, updateHistory);
    }
    scatterForces(p, gravity);
  }

  template <bool Audit>
  void dispatch(const Particles& p, const ContactParams& contact, double dt, bool updateHistory) {
    withContactLaw(contact, [&](const auto& law) { computeContactForces<Audit>(p, law, contact, dt, updateHistory); });
  }

  // The work of the last audited pass's contact forces over one step, with the step's final velocities
  // (summed in contact order: the same for any thread count).
  void contactWork(const Particles& p, const std::vector<double>& finalVelocity, double dt,
                   ContactWork& work) const override {
    work = ContactWork{};
    if (!m_audited || !m_valid) return;
    const std::size_t n = p.size();
    const double* __restrict ux = finalVelocity.data();
    const double* __restrict uy = ux + n;
    const double* __restrict uz = uy + n;
    const double* __restrict ox = uz + n;
    const double* __restrict oy = ox + n;
    const double* __restrict oz = oy + n;
    const std::size_t nc = m_contactSlot.size();
    // Fixed blocks of contacts summed in order: the same sums for any thread count.
    constexpr std::size_t kBlock = 1024;
    const std::int64_t blocks = static_cast<std::int64_t>((nc + kBlock - 1) / kBlock);
    m_blockSums.assign(3 * static_cast<std::size_t>(blocks), 0.0);
    double* __restrict sums = m_blockSums.data();
#pragma omp parallel for schedule(static) num_threads(m_threads)
    for (std::int64_t b = 0; b < blocks; ++b) {
      double blockDamping = 0.0, blockTangential = 0.0, blockDeepest = 0.0;
      const std::size_t end = std::min(nc, static_cast<std::size_t>(b + 1) * kBlock);
      for (std::size_t c = static_cast<std::size_t>(b) * kBlock; c < end; ++c) {
        std::uint32_t i = 0, j = 0;
        double dx = 0.0, dy = 0.0, dz = 0.0;
        contactVector(p, c, i, j, dx, dy, dz);
        const double rinv = 1.0 / std::sqrt(dx * dx + dy * dy + dz * dz);
        const double vr1 = ux[i] - ux[j], vr2 = uy[i] - uy[j], vr3 = uz[i] - uz[j];
        const double vn = (vr1 * dx + vr2 * dy + vr3 * dz) * rinv;
        const double ri = p.radius[i], rj = p.radius[j];
        // Relative velocity of the surfaces at the contact point (the kernel's v_tr; its normal part does no
        // work against the tangential force).
        const double wr1 = (ri * ox[i] + rj * ox[j]) * rinv;
        const double wr2 = (ri * oy[i] + rj * oy[j]) * rinv;
        const double wr3 = (ri * oz[i] + rj * oz[j]) * rinv;
        const double vtr1 = vr1 - (dz * wr2 - dy * wr3);
        const double vtr2 = vr2 - (dx * wr3 - dz * wr1);
        const double vtr3 = vr3 - (dy * wr1 - dx * wr2);
        blockDamping += m_auditDamping[c] * vn;
        blockTangential -= m_auditFx[c] * vtr1 + m_auditFy[c] * vtr2 + m_auditFz[c] * vtr3;
        blockDeepest = std::max(blockDeepest, ri + rj - 1.0 / rinv);
      }
      sums[3 * b] = blockDamping;
      sums[3 * b + 1] = blockTangential;
      sums[3 * b + 2] = blockDeepest;
    }
    double damping = 0.0, tangential = 0.0, deepest = 0.0;
    for (std::int64_t b = 0; b < blocks; ++b) {
      damping += sums[3 * b];
      tangential += sums[3 * b + 1];
      deepest = std::max(deepest, sums[3 * b + 2]);
    }
    work.normalDamping = damping * dt;
    work.tangential = tangential * dt;
    work.maxOverlap = deepest;
  }

  std::vector<ContactHistory> history(const Particles& p) const override {
    std::vector<ContactHistory> out;
    if (!m_valid) {
      for (const auto& h : m_pendingHistory) {
        out.push_back({h.idA, h.idB, h.shear});
      }
      return out;
    }
    out.reserve(m_contactSlot.size());
    for (std::size_t c = 0; c < m_contactSlot.size(); ++c) {
      const std::uint32_t slot = m_contactSlot[c];
      out.push_back({p.id[m_contactI[c]], p.id[m_pairJ[slot]], {m_shearX[c], m_shearY[c], m_shearZ[c]}});
    }
    return out;
  }

  void contactForces(const Particles& p, std::vector<ContactForce>& out) const override {
    out.clear();
    if (!m_valid || m_out.fx.size() < m_contactSlot.size()) return;
    out.resize(m_contactSlot.size());
    for (std::size_t c = 0; c < m_contactSlot.size(); ++c) {
      ContactForce& f = out[c];
      contactVector(p, c, f.i, f.j, f.separation[0], f.separation[1], f.separation[2]);
      f.force = {m_out.fx[c], m_out.fy[c], m_out.fz[c]};
    }
  }

  void setHistory(const Particles&, const std::vector<ContactHistory>& history) override {
    // Stored by id and attached to list slots at the next rebuild.
    m_pendingHistory.clear();
    m_pendingHistory.reserve(history.size());
    for (const auto& h : history) {
      m_pendingHistory.push_back({h.idA, h.idB, h.shear});
    }
    m_valid = false;
  }

  ContactEnergy elasticEnergy(const Particles& p, const ContactParams& k) const override {
    ContactEnergy sum;
    if (!m_valid) return sum;
    const std::size_t nc = m_contactSlot.size();
    for (std::size_t c = 0; c < nc; ++c) {
      std::uint32_t i = 0, j = 0;
      double dx = 0.0, dy = 0.0, dz = 0.0;
      contactVector(p, c, i, j, dx, dy, dz);
      const double radsum = p.radius[i] + p.radius[j];
      const double overlap = radsum - std::sqrt(dx * dx + dy * dy + dz * dz);
      sum.normal += normalElasticEnergy(k, overlap, p.radius[i] * p.radius[j] / radsum);
      // The tangential spring stores kt s^2 / 2 only for the Hooke law (a scaled spring is path dependent).
      if (tangentialSpringStoresEnergy(k)) {
        sum.tangential += 0.5 * k.kt * (m_shearX[c] * m_shearX[c] + m_shearY[c] * m_shearY[c] + m_shearZ[c] * m_shearZ[c]);
      }
    }
    return sum;
  }

  bool energyReady() const override { return m_valid; }

  std::optional<NeighbourList> neighbourList() const override {
    if (!m_valid) return std::nullopt;
    NeighbourList list;
    list.rowStart.assign(m_rowStart.begin(), m_rowStart.end());
    list.partner.assign(m_pairJ.begin(), m_pairJ.end());
    list.image.assign(m_pairImage.begin(), m_pairImage.end());
    list.hold.resize(3 * m_holdX.size());
    for (std::size_t i = 0; i < m_holdX.size(); ++i) {
      list.hold[3 * i] = m_holdX[i];
      list.hold[3 * i + 1] = m_holdY[i];
      list.hold[3 * i + 2] = m_holdZ[i];
    }
    list.holdScale = m_holdScale;
    list.skin = m_skin;
    return list;
  }

  void restoreNeighbourList(const Particles& p, const Box& box, const NeighbourList& list,
                            const std::vector<ContactHistory>& history) override {
    if (list.skin != m_skin) {
      // Built at another skin (or an unknown one): it need not hold every pair this skin's criterion assumes
      // it holds. The next step rebuilds instead (the same physics; not the same bits as the run it continues).
      setHistory(p, history);
      return;
    }
    const std::size_t n = p.size();
    const std::size_t total = list.partner.size();
    bool fits = list.rowStart.size() == n + 1 && list.image.size() == total && list.hold.size() == 3 * n &&
                list.rowStart.front() == 0 && list.rowStart.back() == total && std::isfinite(list.holdScale) &&
                list.holdScale >= 0.0;
    for (std::size_t i = 0; fits && i < n; ++i) {
      fits = list.rowStart[i] <= list.rowStart[i + 1];
      for (std::uint32_t s = list.rowStart[i]; fits && s < list.rowStart[i + 1]; ++s) {
        fits = list.partner[s] > i && list.partner[s] < n && list.image[s] < 27;
      }
    }
    if (!fits) throw ParameterError("the saved neighbour list does not fit the saved grains");
    m_rowStart.assign(list.rowStart.begin(), list.rowStart.end());
    m_pairJ.assign(list.partner.begin(), list.partner.end());
    m_pairImage.assign(list.image.begin(), list.image.end());
    m_lastPairCount = total;
    setImages(box);
    m_holdX.resize(n);
    m_holdY.resize(n);
    m_holdZ.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      m_holdX[i] = list.hold[3 * i];
      m_holdY[i] = list.hold[3 * i + 1];
      m_holdZ[i] = list.hold[3 * i + 2];
    }
    m_holdScale = list.holdScale;
    m_nearValid = false;
    m_pendingHistory.clear();
    m_carried.clear();
    m_historyById.clear();
    for (const auto& h : history) m_historyById.push_back({h.idA, h.idB, h.shear});
    if (m_historyById.empty()) {
      m_contactSlot.clear();
      m_contactI.clear();
      m_shearX.clear();
      m_shearY.clear();
      m_shearZ.clear();
    } else {
      attachHistory(p);
    }
    m_valid = true;
  }

  EngineStats stats() const override {
    EngineStats s;
    s.rebuilds = m_rebuilds;
    s.listScans = m_listScans;
    s.bytes = heldBytes();
    s.pairs = m_pairJ.size();
    s.contacts = m_contactSlot.size();
    return s;
  }

 private:
  // Contact c's pair (i, j) and separation x_i - x_j across the periodic image of its list entry.
  void contactVector(const Particles& p, std::size_t c, std::uint32_t& i, std::uint32_t& j, double& dx, double& dy,
                     double& dz) const {
    const std::uint32_t s = m_contactSlot[c];
    i = m_contactI[c];
    j = m_pairJ[s];
    dx = p.x[i] - p.x[j] - m_imageX[m_pairImage[s]];
    dy = p.y[i] - p.y[j] - m_imageY[m_pairImage[s]];
    dz = p.z[i] - p.z[j] - m_imageZ[m_pairImage[s]];
  }

  struct IdHistory {
    std::int64_t idA;
    std::int64_t idB;
    std::array<double, 3> shear;
  };
  struct IndexHistory {
    std::uint32_t a;
    std::uint32_t b;
    std::array<double, 3> shear;
  };

  // ---- neighbour list ------------------------------------------------------------------------------

  // The largest squared displacement of any grain since the list's rebuild and since the near list's scan
  // (infinite when the grain count changed).
  struct Displacement {
    double sinceList, sinceNear;
  };

  // The hold positions are floats (rounding <= 3e-6 d for |x| < 64 d), so each criterion is made stricter by
  // a margin that covers the rounding of all three coordinates.
  double holdMargin() const { return 1e-5 + 1e-6 * m_holdScale; }
  // (skin / 2 - margin)^2: beyond it a pair outside the list may touch.
  double listLimit() const {
    const double half = std::max(0.0, 0.5 * m_skin - holdMargin());
    return half * half;
  }
  // (delta / 2 - margin)^2: beyond it a listed pair outside the near list may touch.
  double nearLimit() const {
    const double half = std::max(0.0, 0.5 * m_nearGap - holdMargin());
    return half * half;
  }

  Displacement largestDisplacement(const Particles& p) const {
    const std::size_t n = p.size();
    constexpr double kInfinite = std::numeric_limits<double>::infinity();
    if (n != m_holdX.size()) return {kInfinite, kInfinite};
    const bool nearHeld = m_nearValid && m_nearHoldX.size() == n;
    const double* __restrict x = p.x.data();
    const double* __restrict y = p.y.data();
    const double* __restrict z = p.z.data();
    const float* __restrict hx = m_holdX.data();
    const float* __restrict hy = m_holdY.data();
    const float* __restrict hz = m_holdZ.data();
    const float* __restrict nx = nearHeld ? m_nearHoldX.data() : hx;
    const float* __restrict ny = nearHeld ? m_nearHoldY.data() : hy;
    const float* __restrict nz = nearHeld ? m_nearHoldZ.data() : hz;
    double sinceList = 0.0;
    double sinceNear = 0.0;
#pragma omp parallel for schedule(static) reduction(max : sinceList, sinceNear) num_threads(m_threads)
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = x[i] - hx[i];
      const double dy = y[i] - hy[i];
      const double dz = z[i] - hz[i];
      sinceList = std::max(sinceList, dx * dx + dy * dy + dz * dz);
      const double ex = x[i] - nx[i];
      const double ey = y[i] - ny[i];
      const double ez = z[i] - nz[i];
      sinceNear = std::max(sinceNear, ex * ex + ey * ey + ez * ez);
    }
    return {sinceList, nearHeld ? sinceNear : kInfinite};
  }

  void rebuild(Particles& p, const Box& box) {
    captureHistory();
    wrapPositions(p, box);
    sortByCell(p, box);
    buildPairs(p, box);
    attachHistory(p);
    const std::size_t n = p.size();
    m_holdX.resize(n);
    m_holdY.resize(n);
    m_holdZ.resize(n);
    m_holdScale = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      m_holdX[i] = static_cast<float>(p.x[i]);
      m_holdY[i] = static_cast<float>(p.y[i]);
      m_holdZ[i] = static_cast<float>(p.z[i]);
      m_holdScale = std::max({m_holdScale, std::fabs(p.x[i]), std::fabs(p.y[i]), std::fabs(p.z[i])});
    }
    m_valid = true;
    ++m_rebuilds;
  }

  // Contact history of the current list as grain-index pairs, to be re-attached after the re-sort; or, after
  // an external setHistory, keyed by grain id.
  void captureHistory() {
    m_carried.clear();
    if (!m_valid) {
      m_historyById = std::move(m_pendingHistory);
      m_pendingHistory.clear();
      return;
    }
    m_carried.reserve(m_contactSlot.size());
    for (std::size_t c = 0; c < m_contactSlot.size(); ++c) {
      const std::uint32_t slot = m_contactSlot[c];
      m_carried.push_back({m_contactI[c], m_pairJ[slot], {m_shearX[c], m_shearY[c], m_shearZ[c]}});
    }
  }

  static void wrapPositions(Particles& p, const Box& box) {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      double& x = p.x[i];
      double& y = p.y[i];
      if (x < 0.0 || x >= box.lx) {
        x -= std::floor(x / box.lx) * box.lx;
        if (x >= box.lx) x -= box.lx;
      }
      if (y < 0.0 || y >= box.ly) {
        y -= std::floor(y / box.ly) * box.ly;
        if (y >= box.ly) y -= box.ly;
      }
      if (box.periodicZ()) {
        double& z = p.z[i];
        if (z < 0.0 || z >= box.lz) {
          z -= std::floor(z / box.lz) * box.lz;
          if (z >= box.lz) z -= box.lz;
        }
      }
    }
  }

  // Bins grains into cells of edge >= the largest cutoff and re-orders them cell by cell (counting sort,
  // stable), so that neighbours are near each other in memory.
  void sortByCell(Particles& p, const Box& box) {
    const std::size_t n = p.size();
    double largestRadius = 0.0;
    double zMin = 0.0;
    double zMax = 0.0;
    if (n > 0) {
      zMin = zMax = p.z[0];
    }
    for (std::size_t i = 0; i < n; ++i) {
      largestRadius = std::max(largestRadius, p.radius[i]);
      zMin = std::min(zMin, p.z[i]);
      zMax = std::max(zMax, p.z[i]);
    }
    const double cutoff = 2.0 * largestRadius + m_skin;
    m_cellsX = static_cast<int>(std::floor(box.lx / cutoff));
    m_cellsY = static_cast<int>(std::floor(box.ly / cutoff));
    if (m_cellsX < 3 || m_cellsY < 3) {
      std::ostringstream message;
      message << "the periodic box (" << box.lx << " x " << box.ly
              << " d) must be at least 3 neighbour cutoffs (3 x " << cutoff
              << " d) long in x and y: enlarge the box or reduce the skin";
      throw ParameterError(message.str());
    }
    if (box.periodicZ()) {
      zMin = 0.0;
      m_cellsZ = static_cast<int>(std::floor(box.lz / cutoff));
      if (m_cellsZ < 3) {
        std::ostringstream message;
        message << "the periodic z length (" << box.lz << " d) must be at least 3 neighbour cutoffs (3 x "
                << cutoff << " d): enlarge the box or reduce the skin";
        throw ParameterError(message.str());
      }
      m_cellEdgeZ = box.lz / m_cellsZ;
    } else {
      m_cellsZ = static_cast<int>(std::floor((zMax - zMin) / cutoff)) + 1;
      m_cellEdgeZ = cutoff;
    }
    const double invEdgeX = m_cellsX / box.lx;
    const double invEdgeY = m_cellsY / box.ly;
    const std::size_t cellCount = static_cast<std::size_t>(m_cellsX) * m_cellsY * m_cellsZ;

    m_cellOf.resize(n);
    m_cellStart.assign(cellCount + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const int cx = std::min(static_cast<int>(p.x[i] * invEdgeX), m_cellsX - 1);
      const int cy = std::min(static_cast<int>(p.y[i] * invEdgeY), m_cellsY - 1);
      const int cz = std::min(static_cast<int>((p.z[i] - zMin) / m_cellEdgeZ), m_cellsZ - 1);
      const std::uint32_t cell = static_cast<std::uint32_t>((cz * m_cellsY + cy) * m_cellsX + cx);
      m_cellOf[i] = cell;
      ++m_cellStart[cell + 1];
    }
    std::partial_sum(m_cellStart.begin(), m_cellStart.end(), m_cellStart.begin());
    std::vector<std::uint32_t>& order = m_order;
    order.resize(n);
    {
      std::vector<std::uint32_t> next(m_cellStart.begin(), m_cellStart.end() - 1);
      for (std::size_t i = 0; i < n; ++i) {
        order[next[m_cellOf[i]]++] = static_cast<std::uint32_t>(i);
      }
    }
    p.permute(order, m_permuteScratch, m_threads);
    for (std::size_t c = 0; c < cellCount; ++c) {
      for (std::uint32_t k = m_cellStart[c]; k < m_cellStart[c + 1]; ++k) {
        m_cellOf[k] = static_cast<std::uint32_t>(c);
      }
    }
  }

  // The offsets of the 27 periodic images.
  void setImages(const Box& box) {
    m_imageX = {};
    m_imageY = {};
    m_imageZ = {};
    for (int ix = -1; ix <= 1; ++ix) {
      for (int iy = -1; iy <= 1; ++iy) {
        for (int iz = -1; iz <= 1; ++iz) {
          m_imageX[imageCode(ix, iy, iz)] = ix * box.lx;
          m_imageY[imageCode(ix, iy, iz)] = iy * box.ly;
          m_imageZ[imageCode(ix, iy, iz)] = iz * box.lz;
        }
      }
    }
  }

  // Half list: every pair (i, j), i < j, closer than r_i + r_j + skin, except pairs of two fixed grains.
  void buildPairs(const Particles& p, const Box& box) {
    const std::size_t n = p.size();
    m_pairJ.clear();
    m_pairImage.clear();
    m_rowStart.assign(n + 1, 0);
    setImages(box);
    const bool periodicZ = box.periodicZ();
    // Rows are built in parallel, each thread over a contiguous range of grains into its own buffers,
    // then concatenated in row order (the list does not depend on the thread count).
    const int threads = std::max(1, std::min<int>(m_threads, static_cast<int>(n / 1024) + 1));
    const std::vector<std::size_t> bounds = evenSplit(n, threads);
    m_threadPairs.resize(threads);
    m_threadImages.resize(threads);
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      // Thread-local buffers (vectors owned by one thread, so no false sharing of their end pointers),
      // sized from the last build and grown cell by cell; appends are branch-free. The first thread's are the
      // list's own arrays (the old list is no longer needed: its history was captured by grain index), so
      // that one thread builds the list in place and more threads copy only the later rows.
      Column<std::uint32_t> pairJ;
      Column<std::uint8_t> pairImage;
      if (t == 0) {
        pairJ.swap(m_pairJ);
        pairImage.swap(m_pairImage);
      }
      resizeWithHeadroom(pairJ, m_lastPairCount / threads + m_lastPairCount / (8 * threads) + 1024);
      pairImage.resize(pairJ.size());
      std::size_t count = 0;
      std::uint32_t stencilCell = ~0u;
      std::array<std::uint32_t, 27> stencilOther{};
      std::array<std::uint8_t, 27> stencilCode{};
      int stencilSize = 0;
      for (std::size_t i = bounds[t]; i < bounds[t + 1]; ++i) {
        m_rowStart[i] = static_cast<std::uint32_t>(count);  // local offset for now
        const std::uint32_t cell = m_cellOf[i];
        if (cell != stencilCell) {
          // Grains are sorted by cell: the 27 neighbour cells and their image codes change only here.
          stencilCell = cell;
          stencilSize = stencilOf(cell, periodicZ, stencilOther, stencilCode);
        }
        const double xi = p.x[i];
        const double yi = p.y[i];
        const double zi = p.z[i];
        const double ri = p.radius[i];
        const bool fixedI = p.fixed[i] != 0;
        for (int q = 0; q < stencilSize; ++q) {
          const std::uint32_t other = stencilOther[q];
          const std::uint32_t end = m_cellStart[other + 1];
          if (end <= i + 1) continue;  // the whole cell precedes i: its pairs with i are in earlier rows
          std::uint32_t j = std::max<std::uint32_t>(m_cellStart[other], static_cast<std::uint32_t>(i + 1));
          const std::uint8_t code = stencilCode[q];
          const double ox = m_imageX[code];
          const double oy = m_imageY[code];
          const double oz = m_imageZ[code];
          if (pairJ.size() < count + (end - j)) {
            // By a quarter (a first build starts from nothing): doubling would leave up to twice the list.
            const std::size_t grown = std::max<std::size_t>(pairJ.size() + pairJ.size() / 4, count + (end - j) + 1024);
            pairJ.resize(grown);
            pairImage.resize(grown);
          }
          for (; j < end; ++j) {
            const double ddx = xi - p.x[j] - ox;
            const double ddy = yi - p.y[j] - oy;
            const double ddz = zi - p.z[j] - oz;
            const double cut = ri + p.radius[j] + m_skin;
            const bool near = ddx * ddx + ddy * ddy + ddz * ddz < cut * cut;
            pairJ[count] = j;
            pairImage[count] = code;
            count += (near && !(fixedI && p.fixed[j])) ? 1 : 0;
          }
        }
      }
      pairJ.resize(count);
      pairImage.resize(count);
      // Grown past its need (a first build) and kept as the list (one thread; with more, concatenateRows
      // sizes the list).
      if (threads == 1 && pairJ.capacity() > count + count / 8 + 4096) {
        pairJ.shrink_to_fit();
        pairImage.shrink_to_fit();
      }
      m_threadPairs[t] = std::move(pairJ);
      m_threadImages[t] = std::move(pairImage);
    }
    concatenateRows(bounds, threads);
  }

  // The cells around `cell` (27, or fewer at a wall in z) with the periodic image code of each.
  int stencilOf(std::uint32_t cell, bool periodicZ, std::array<std::uint32_t, 27>& other,
                std::array<std::uint8_t, 27>& code) const {
    const int perLayer = m_cellsX * m_cellsY;
    const int cz = static_cast<int>(cell) / perLayer;
    const int cy = (static_cast<int>(cell) % perLayer) / m_cellsX;
    const int cx = static_cast<int>(cell) % m_cellsX;
    int size = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      int nz = cz + dz;
      int iz = 0;
      if (periodicZ) {
        if (nz < 0) { nz += m_cellsZ; iz = -1; }
        if (nz >= m_cellsZ) { nz -= m_cellsZ; iz = 1; }
      } else if (nz < 0 || nz >= m_cellsZ) {
        continue;
      }
      for (int dy = -1; dy <= 1; ++dy) {
        int ny = cy + dy;
        int iy = 0;
        if (ny < 0) { ny += m_cellsY; iy = -1; }
        if (ny >= m_cellsY) { ny -= m_cellsY; iy = 1; }
        for (int dx = -1; dx <= 1; ++dx) {
          int nx = cx + dx;
          int ix = 0;
          if (nx < 0) { nx += m_cellsX; ix = -1; }
          if (nx >= m_cellsX) { nx -= m_cellsX; ix = 1; }
          other[size] = static_cast<std::uint32_t>((nz * m_cellsY + ny) * m_cellsX + nx);
          code[size] = imageCode(ix, iy, iz);
          ++size;
        }
      }
    }
    return size;
  }

  // The threads' row buffers (m_threadPairs, m_threadImages: rows [bounds[t], bounds[t + 1]) with offsets
  // local to each thread) joined in row order into the list.
  void concatenateRows(const std::vector<std::size_t>& bounds, int threads) {
    const std::size_t n = m_rowStart.size() - 1;
    std::size_t total = 0;
    std::vector<std::size_t> offsets(threads + 1, 0);
    for (int t = 0; t < threads; ++t) {
      offsets[t] = total;
      total += m_threadPairs[t].size();
    }
    if (total > 0xFFFFFFF0u) {
      throw ParameterError("too many neighbour pairs for 32-bit slots: reduce the skin or the grain count");
    }
    m_pairJ.swap(m_threadPairs[0]);  // the first thread's rows, in place
    m_pairImage.swap(m_threadImages[0]);
    resizeWithHeadroom(m_pairJ, total);
    resizeWithHeadroom(m_pairImage, total);
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      const std::size_t offset = offsets[t];
      if (t > 0) {
        std::copy(m_threadPairs[t].begin(), m_threadPairs[t].end(), m_pairJ.begin() + offset);
        std::copy(m_threadImages[t].begin(), m_threadImages[t].end(), m_pairImage.begin() + offset);
      }
      // Release the per-thread copies: they would otherwise double the list's memory between rebuilds.
      Column<std::uint32_t>().swap(m_threadPairs[t]);
      Column<std::uint8_t>().swap(m_threadImages[t]);
      for (std::size_t i = bounds[t]; i < bounds[t + 1]; ++i) {
        m_rowStart[i] += static_cast<std::uint32_t>(offset);
      }
    }
    m_rowStart[n] = static_cast<std::uint32_t>(total);
    m_lastPairCount = total;
  }

  // Finds the list slot of each remembered contact; a pair stored in the other order gets the opposite
  // shear (the tangential displacement of i relative to j).
  void attachHistory(const Particles& p) {
    const std::size_t n = p.size();
    m_contactSlot.clear();
    m_contactI.clear();
    m_shearX.clear();
    m_shearY.clear();
    m_shearZ.clear();
    std::vector<IndexHistory> remembered;
    if (!m_historyById.empty()) {
      // id -> index. Ids are arbitrary 64-bit values: sort (id, index) pairs and search.
      std::vector<std::pair<std::int64_t, std::uint32_t>> byId(n);
      for (std::size_t i = 0; i < n; ++i) {
        byId[i] = {p.id[i], static_cast<std::uint32_t>(i)};
      }
      std::sort(byId.begin(), byId.end());
      auto indexOf = [&](std::int64_t id) -> std::int64_t {
        auto it = std::lower_bound(byId.begin(), byId.end(), std::make_pair(id, std::uint32_t{0}));
        if (it == byId.end() || it->first != id) return -1;
        return it->second;
      };
      for (const auto& h : m_historyById) {
        const std::int64_t a = indexOf(h.idA);
        const std::int64_t b = indexOf(h.idB);
        if (a < 0 || b < 0 || a == b) continue;
        remembered.push_back({static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), h.shear});
      }
      m_historyById.clear();
    } else {
      // Old indices -> new ones through the inverse of the sort's permutation.
      Column<std::uint32_t>& newIndex = m_cellOf;  // free until the next rebuild's binning
      newIndex.resize(n);
      for (std::size_t k = 0; k < n; ++k) newIndex[m_order[k]] = static_cast<std::uint32_t>(k);
      remembered.swap(m_carried);
      for (auto& h : remembered) {
        h.a = newIndex[h.a];
        h.b = newIndex[h.b];
      }
    }
    // (slot << 32 | entry) keys: sorting them orders the contacts by slot.
    std::vector<std::uint64_t> keys;
    keys.reserve(remembered.size());
    for (std::size_t e = 0; e < remembered.size(); ++e) {
      std::uint32_t a = remembered[e].a;
      std::uint32_t b = remembered[e].b;
      if (a > b) std::swap(a, b);
      for (std::uint32_t s = m_rowStart[a]; s < m_rowStart[a + 1]; ++s) {
        if (m_pairJ[s] == b) {
          keys.push_back((static_cast<std::uint64_t>(s) << 32) | e);
          break;
        }
      }
    }
    std::sort(keys.begin(), keys.end());
    m_contactSlot.resize(keys.size());
    m_contactI.resize(keys.size());
    m_shearX.resize(keys.size());
    m_shearY.resize(keys.size());
    m_shearZ.resize(keys.size());
    for (std::size_t c = 0; c < keys.size(); ++c) {
      const IndexHistory& h = remembered[keys[c] & 0xFFFFFFFFu];
      const double sign = h.a < h.b ? 1.0 : -1.0;
      m_contactSlot[c] = static_cast<std::uint32_t>(keys[c] >> 32);
      m_contactI[c] = std::min(h.a, h.b);
      m_shearX[c] = sign * h.shear[0];
      m_shearY[c] = sign * h.shear[1];
      m_shearZ[c] = sign * h.shear[2];
    }
  }

  // ---- per step ------------------------------------------------------------------------------------

  // Whether the listed pair in slot s touches: the one test of both scans (the same arithmetic, so the same
  // contacts whichever scan runs). d2 is its squared distance, for the near list.
  [[gnu::always_inline]] inline bool touches(const double* __restrict x, const double* __restrict y,
                                             const double* __restrict z, const double* __restrict radius,
                                             std::uint32_t i, std::uint32_t s, double& d2, double& radsum) const {
    const std::uint32_t j = m_pairJ[s];
    const std::uint8_t code = m_pairImage[s];
    const double dx = x[i] - x[j] - m_imageX[code];
    const double dy = y[i] - y[j] - m_imageY[code];
    const double dz = z[i] - z[j] - m_imageZ[code];
    radsum = radius[i] + radius[j];
    d2 = dx * dx + dy * dy + dz * dz;
    return d2 < radsum * radsum;
  }

  // The touching pairs among the whole list (in slot order), and the near list: the listed pairs closer than
  // r_i + r_j + delta. Until some grain has moved delta / 2 (less the holds' rounding), no listed pair outside
  // the near list can touch, so the steps between scan the near list alone (scanNear) and find the same
  // contacts.
  void scanList(const Particles& p) {
    const std::size_t n = p.size();
    const int threads = std::max(1, std::min<int>(m_threads, static_cast<int>(n / 256) + 1));
    m_threadSlots.resize(threads);
    m_threadContactI.resize(threads);
    m_threadNear.resize(threads);
    m_threadNearI.resize(threads);
    // Balance rows by their pair counts.
    std::vector<std::size_t> rowBounds(threads + 1, n);
    rowBounds[0] = 0;
    {
      const std::size_t totalPairs = m_pairJ.size();
      std::size_t row = 0;
      for (int t = 1; t < threads; ++t) {
        const std::size_t target = totalPairs * t / threads;
        while (row < n && m_rowStart[row] < target) ++row;
        rowBounds[t] = row;
      }
    }
    const double* __restrict x = p.x.data();
    const double* __restrict y = p.y.data();
    const double* __restrict z = p.z.data();
    const double* __restrict radius = p.radius.data();
    const std::uint32_t* __restrict rowStart = m_rowStart.data();
    const double nearGap = m_nearGap;
    m_nearHoldX.resize(n);
    m_nearHoldY.resize(n);
    m_nearHoldZ.resize(n);
    m_threadCounts.assign(threads, 0);
    m_threadNearCounts.assign(threads, 0);
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      std::vector<std::uint32_t>& out = m_threadSlots[t];
      std::vector<std::uint32_t>& outI = m_threadContactI[t];
      std::vector<std::uint32_t>& nearOut = m_threadNear[t];
      std::vector<std::uint32_t>& nearOutI = m_threadNearI[t];
      std::size_t count = 0;
      std::size_t nearCount = 0;
      for (std::size_t i = rowBounds[t]; i < rowBounds[t + 1]; ++i) {
        const std::uint32_t begin = rowStart[i];
        const std::uint32_t end = rowStart[i + 1];
        if (out.size() < count + (end - begin)) {
          resizeWithHeadroom(out, count + (end - begin) + 64);
          outI.resize(out.size());
        }
        if (nearOut.size() < nearCount + (end - begin)) {
          resizeWithHeadroom(nearOut, nearCount + (end - begin) + 64);
          nearOutI.resize(nearOut.size());
        }
        std::uint32_t* __restrict slots = out.data();
        std::uint32_t* __restrict slotI = outI.data();
        std::uint32_t* __restrict near = nearOut.data();
        std::uint32_t* __restrict nearI = nearOutI.data();
        const std::uint32_t row = static_cast<std::uint32_t>(i);
        for (std::uint32_t s = begin; s < end; ++s) {
          double d2 = 0.0, radsum = 0.0;
          const bool touching = touches(x, y, z, radius, row, s, d2, radsum);
          const double reach = radsum + nearGap;
          slots[count] = s;
          slotI[count] = row;
          count += touching ? 1 : 0;
          near[nearCount] = s;
          nearI[nearCount] = row;
          nearCount += d2 < reach * reach ? 1 : 0;
        }
        m_nearHoldX[i] = static_cast<float>(x[i]);
        m_nearHoldY[i] = static_cast<float>(y[i]);
        m_nearHoldZ[i] = static_cast<float>(z[i]);
      }
      m_threadCounts[t] = count;
      m_threadNearCounts[t] = nearCount;
#pragma omp barrier
#pragma omp single
      placeCounts(threads);
      carryHistory(t, rowStart[rowBounds[t]]);
    }
    swapInContacts();
    m_nearValid = true;
    ++m_listScans;
  }

  // The touching pairs among the near list (see scanList): each thread scans the near pairs its list scan
  // found, so the split of the work is the list scan's.
  void scanNear(const Particles& p) {
    const int threads = static_cast<int>(m_threadNear.size());
    m_threadSlots.resize(threads);
    m_threadContactI.resize(threads);
    const double* __restrict x = p.x.data();
    const double* __restrict y = p.y.data();
    const double* __restrict z = p.z.data();
    const double* __restrict radius = p.radius.data();
    m_threadCounts.assign(threads, 0);
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      const std::uint32_t* __restrict near = m_threadNear[t].data();
      const std::uint32_t* __restrict nearI = m_threadNearI[t].data();
      const std::size_t nearCount = m_threadNearCounts[t];
      std::vector<std::uint32_t>& out = m_threadSlots[t];
      std::vector<std::uint32_t>& outI = m_threadContactI[t];
      std::size_t count = 0;
      // In blocks, so that the output holds about the contacts, not the near pairs.
      constexpr std::size_t kBlock = 256;
      for (std::size_t k0 = 0; k0 < nearCount; k0 += kBlock) {
        const std::size_t k1 = std::min(nearCount, k0 + kBlock);
        if (out.size() < count + (k1 - k0)) {
          resizeWithHeadroom(out, count + (k1 - k0));
          outI.resize(out.size());
        }
        std::uint32_t* __restrict slots = out.data();
        std::uint32_t* __restrict slotI = outI.data();
        for (std::size_t k = k0; k < k1; ++k) {
          const std::uint32_t s = near[k];
          const std::uint32_t i = nearI[k];
          double d2 = 0.0, radsum = 0.0;
          const bool touching = touches(x, y, z, radius, i, s, d2, radsum);
          slots[count] = s;
          slotI[count] = i;
          count += touching ? 1 : 0;
        }
      }
      m_threadCounts[t] = count;
#pragma omp barrier
#pragma omp single
      placeCounts(threads);
      carryHistory(t, nearCount > 0 ? near[0] : 0u);
    }
    swapInContacts();
  }

  // Where each thread's contacts go in the new contact list (m_threadCounts -> m_threadOffsets), and room
  // for them.
  void placeCounts(int threads) {
    std::size_t total = 0;
    m_threadOffsets.assign(threads + 1, 0);
    for (int u = 0; u < threads; ++u) {
      m_threadOffsets[u] = total;
      total += m_threadCounts[u];
    }
    m_threadOffsets[threads] = total;
    resizeWithHeadroom(m_newSlot, total);
    resizeWithHeadroom(m_newContactI, total);
    resizeWithHeadroom(m_newShearX, total);
    resizeWithHeadroom(m_newShearY, total);
    resizeWithHeadroom(m_newShearZ, total);
  }

  // Thread t places its slots and carries their history: both slot lists are increasing, and the old
  // contacts of this thread's range start where its first slot (firstSlot) would be. A pair that separated
  // has lost its history.
  void carryHistory(int t, std::uint32_t firstSlot) {
    const std::size_t offset = m_threadOffsets[t];
    const std::size_t count = m_threadCounts[t];
    if (count == 0) return;
    std::copy_n(m_threadSlots[t].data(), count, m_newSlot.data() + offset);
    std::copy_n(m_threadContactI[t].data(), count, m_newContactI.data() + offset);
    std::size_t old = static_cast<std::size_t>(
        std::lower_bound(m_contactSlot.begin(), m_contactSlot.end(), firstSlot) - m_contactSlot.begin());
    const std::size_t oldCount = m_contactSlot.size();
    for (std::size_t c = offset; c < offset + count; ++c) {
      const std::uint32_t s = m_newSlot[c];
      while (old < oldCount && m_contactSlot[old] < s) ++old;
      const bool kept = old < oldCount && m_contactSlot[old] == s;
      m_newShearX[c] = kept ? m_shearX[old] : 0.0;
      m_newShearY[c] = kept ? m_shearY[old] : 0.0;
      m_newShearZ[c] = kept ? m_shearZ[old] : 0.0;
    }
  }

  void swapInContacts() {
    m_contactSlot.swap(m_newSlot);
    m_contactI.swap(m_newContactI);
    m_shearX.swap(m_newShearX);
    m_shearY.swap(m_newShearY);
    m_shearZ.swap(m_newShearZ);
  }

  // Contacts per chunk of the force kernel, and one chunk's inputs gathered from the grains into contiguous
  // arrays (they stay in L1).
  static constexpr std::size_t kChunk = 64;
  struct ChunkInputs {
    alignas(64) double dx[kChunk], dy[kChunk], dz[kChunk], vrx[kChunk], vry[kChunk], vrz[kChunk];
    alignas(64) double wsx[kChunk], wsy[kChunk], wsz[kChunk], meff[kChunk], radsum[kChunk], reff[kChunk];
  };

  // The separation (with its periodic image), relative velocity, radius-weighted spins, effective mass and
  // radii of the m contacts in `slot` (whose first grains are `first`).
  [[gnu::always_inline]] inline void gatherChunk(const Particles& p, const std::uint32_t* __restrict slot,
                                                 const std::uint32_t* __restrict first, std::size_t m,
                                                 ChunkInputs& in) const {
    const std::uint32_t* __restrict pairJ = m_pairJ.data();
    const std::uint8_t* __restrict image = m_pairImage.data();
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t s = slot[k];
      const std::uint32_t i = first[k];
      const std::uint32_t j = pairJ[s];
      in.dx[k] = p.x[i] - p.x[j] - m_imageX[image[s]];
      in.dy[k] = p.y[i] - p.y[j] - m_imageY[image[s]];
      in.dz[k] = p.z[i] - p.z[j] - m_imageZ[image[s]];
      in.vrx[k] = p.vx[i] - p.vx[j];
      in.vry[k] = p.vy[i] - p.vy[j];
      in.vrz[k] = p.vz[i] - p.vz[j];
      const double ri = p.radius[i];
      const double rj = p.radius[j];
      in.wsx[k] = ri * p.wx[i] + rj * p.wx[j];
      in.wsy[k] = ri * p.wy[i] + rj * p.wy[j];
      in.wsz[k] = ri * p.wz[i] + rj * p.wz[j];
      const double mi = p.mass[i];
      const double mj = p.mass[j];
      // A fixed partner contributes no mass: m_eff is the mobile grain's mass.
      double meff = mi * mj / (mi + mj);
      if (p.fixed[i]) meff = mj;
      if (p.fixed[j]) meff = mi;
      in.meff[k] = meff;
      in.radsum[k] = ri + rj;
      in.reff[k] = ri * rj / (ri + rj);
    }
  }

  // The tangential law's constants for one force evaluation: kt, gamma_t (and their ratio), the time step the
  // history grows by and whether it is projected (0 and 0 when the history is not updated).
  struct ShearConstants {
    double kt, gammaT, gammaTOverKt, step, project;
  };

  // LAMMPS's tangential history term by term: the shear displacement s incremented by the sliding velocity
  // vtr, projected onto the tangent plane of del, the spring and dashpot force f scaled by the law's factor,
  // then both limited by Coulomb, |f| <= fnLimit (the history rescaled to the force at the limit).
  [[gnu::always_inline]] static inline void tangential(double& s1, double& s2, double& s3, double& fs1, double& fs2,
                                                       double& fs3, double vtr1, double vtr2, double vtr3, double delx,
                                                       double dely, double delz, double rsqinv, double fnLimit,
                                                       double meff, double scale, const ShearConstants& c) {
    s1 += vtr1 * c.step;
    s2 += vtr2 * c.step;
    s3 += vtr3 * c.step;
    const double shrmag = std::sqrt(s1 * s1 + s2 * s2 + s3 * s3);
    const double rsht = (s1 * delx + s2 * dely + s3 * delz) * rsqinv * c.project;
    s1 -= rsht * delx;
    s2 -= rsht * dely;
    s3 -= rsht * delz;
    fs1 = -scale * (c.kt * s1 + meff * c.gammaT * vtr1);
    fs2 = -scale * (c.kt * s2 + meff * c.gammaT * vtr2);
    fs3 = -scale * (c.kt * s3 + meff * c.gammaT * vtr3);
    const double fs = std::sqrt(fs1 * fs1 + fs2 * fs2 + fs3 * fs3);
    const bool slide = fs > fnLimit;
    const bool rescale = slide && shrmag != 0.0;
    const double ratio = slide ? (rescale ? fnLimit / fs : 0.0) : 1.0;
    const double g1 = meff * c.gammaTOverKt * vtr1;
    const double g2 = meff * c.gammaTOverKt * vtr2;
    const double g3 = meff * c.gammaTOverKt * vtr3;
    s1 = rescale ? ratio * (s1 + g1) - g1 : s1;
    s2 = rescale ? ratio * (s2 + g2) - g2 : s2;
    s3 = rescale ? ratio * (s3 + g3) - g3 : s3;
    fs1 *= ratio;
    fs2 *= ratio;
    fs3 *= ratio;
  }

  // LAMMPS gran/hooke/history (and gran/hertz/history), term by term. Contacts go in chunks of kChunk: the
  // inputs of a chunk are gathered into small contiguous arrays (they stay in L1), then the kernel runs over
  // them vectorised (no hardware gathers), writing the shear history in place and the force and torque
  // direction of each contact for the scatter.
  template <bool Audit, typename Law>
  void computeContactForces(const Particles& p, const Law& law, const ContactParams& contact, double dt,
                            bool updateHistory) {
    const std::size_t nc = m_contactSlot.size();
    m_out.resize(nc);
    if constexpr (Audit) {
      for (auto* v : {&m_auditDamping, &m_auditFx, &m_auditFy, &m_auditFz}) v->resize(nc);
    }
    double* __restrict auditDamping = m_auditDamping.data();
    double* __restrict auditFx = m_auditFx.data();
    double* __restrict auditFy = m_auditFy.data();
    double* __restrict auditFz = m_auditFz.data();
    const Law evaluate = law;  // a local copy: its constants stay in registers across the SIMD loop
    const double mu = contact.mu;
    const ShearConstants shear{contact.kt, contact.gammaT, contact.kt > 0.0 ? contact.gammaT / contact.kt : 0.0,
                               updateHistory ? dt : 0.0, updateHistory ? 1.0 : 0.0};
    const std::uint32_t* __restrict slot = m_contactSlot.data();
    const std::uint32_t* __restrict contactI = m_contactI.data();
    double* __restrict sxa = m_shearX.data();
    double* __restrict sya = m_shearY.data();
    double* __restrict sza = m_shearZ.data();
    double* __restrict fxa = m_out.fx.data();
    double* __restrict fya = m_out.fy.data();
    double* __restrict fza = m_out.fz.data();
    double* __restrict t1a = m_out.t1.data();
    double* __restrict t2a = m_out.t2.data();
    double* __restrict t3a = m_out.t3.data();
    const std::int64_t chunks = static_cast<std::int64_t>((nc + kChunk - 1) / kChunk);
#pragma omp parallel for schedule(static) num_threads(m_threads)
    for (std::int64_t chunk = 0; chunk < chunks; ++chunk) {
      const std::size_t c0 = static_cast<std::size_t>(chunk) * kChunk;
      const std::size_t m = std::min(kChunk, nc - c0);
      ChunkInputs in;
      gatherChunk(p, slot + c0, contactI + c0, m, in);
#pragma omp simd
      for (std::size_t k = 0; k < m; ++k) {
        const double delx = in.dx[k];
        const double dely = in.dy[k];
        const double delz = in.dz[k];
        const double rsq = delx * delx + dely * dely + delz * delz;
        const double r = std::sqrt(rsq);
        const double rinv = 1.0 / r;
        const double rsqinv = 1.0 / rsq;
        const double meff = in.meff[k];
        const double radsum = in.radsum[k];

        // Relative velocity, its normal and tangential parts.
        const double vr1 = in.vrx[k];
        const double vr2 = in.vry[k];
        const double vr3 = in.vrz[k];
        const double vnnr = vr1 * delx + vr2 * dely + vr3 * delz;
        const double vt1 = vr1 - delx * vnnr * rsqinv;
        const double vt2 = vr2 - dely * vnnr * rsqinv;
        const double vt3 = vr3 - delz * vnnr * rsqinv;
        const double wr1 = in.wsx[k] * rinv;
        const double wr2 = in.wsy[k] * rinv;
        const double wr3 = in.wsz[k] * rinv;

        // Normal force per unit distance along del (the law's, term by term as LAMMPS): spring plus dashpot,
        // the attractive part kept.
        const NormalForce normal = evaluate(radsum - r, in.reff[k], meff, vnnr, rinv, rsqinv);
        const double ccel = normal.force;
        const double scale = normal.tangentialScale;
        const double dashpot = normal.dashpot;  // force per normal speed

        // Tangential relative velocity at the contact point, rotations included.
        const double vtr1 = vt1 - (delz * wr2 - dely * wr3);
        const double vtr2 = vt2 - (delx * wr3 - delz * wr1);
        const double vtr3 = vt3 - (dely * wr1 - delx * wr2);

        // Shear history and tangential force, truncated by Coulomb on the whole normal force.
        double s1 = sxa[c0 + k], s2 = sya[c0 + k], s3 = sza[c0 + k];
        double fs1, fs2, fs3;
        tangential(s1, s2, s3, fs1, fs2, fs3, vtr1, vtr2, vtr3, delx, dely, delz, rsqinv, mu * std::fabs(ccel * r),
                   meff, scale, shear);

        if constexpr (Audit) {
          // The dashpot's force against the normal motion and the tangential force, kept for contactWork().
          auditDamping[c0 + k] = dashpot * vnnr * rinv;
          auditFx[c0 + k] = fs1;
          auditFy[c0 + k] = fs2;
          auditFz[c0 + k] = fs3;
        }
        sxa[c0 + k] = s1;
        sya[c0 + k] = s2;
        sza[c0 + k] = s3;
        fxa[c0 + k] = delx * ccel + fs1;
        fya[c0 + k] = dely * ccel + fs2;
        fza[c0 + k] = delz * ccel + fs3;
        // Torque on i is -r_i * t, on j -r_j * t (lever arms are the radii).
        t1a[c0 + k] = rinv * (dely * fs3 - delz * fs2);
        t2a[c0 + k] = rinv * (delz * fs1 - delx * fs3);
        t3a[c0 + k] = rinv * (delx * fs2 - dely * fs1);
      }
    }
  }

  // Accumulates forces and torques grain by grain in contact order. Thread t owns the grains of one index
  // range [lo, hi) and adds only to them, so there are no races and the sums do not depend on the thread
  // count. Contacts are ordered by i and every listed pair has j > i, so thread t needs only the contacts
  // before the first one with i >= hi: those before its own i-range touch its grains through j alone. The
  // ranges are placed so that this uneven work balances (thread t starts at contact fraction
  // 1 - (1 - t/T)^1.25).
  void scatterForces(Particles& p, const Eigen::Vector3d& gravity) {
    const std::size_t n = p.size();
    const std::size_t nc = m_contactSlot.size();
    const int threads = std::max(1, std::min<int>(m_threads, static_cast<int>(n / 256) + 1));
    const std::uint32_t* __restrict slot = m_contactSlot.data();
    const std::uint32_t* __restrict contactI = m_contactI.data();
    const std::uint32_t* __restrict pairJ = m_pairJ.data();
    auto firstContactWithIAtLeast = [&](std::size_t grain) {
      std::size_t lo = 0, hi = nc;
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (contactI[mid] < grain) lo = mid + 1; else hi = mid;
      }
      return lo;
    };
    std::vector<std::size_t> grainBounds = evenSplit(n, threads);
    if (nc > 0) {
      for (int t = 1; t < threads; ++t) {
        const double fraction = 1.0 - std::pow(1.0 - static_cast<double>(t) / threads, 1.25);
        const std::size_t c = std::min(nc - 1, static_cast<std::size_t>(fraction * static_cast<double>(nc)));
        grainBounds[t] = std::max<std::size_t>(grainBounds[t - 1], contactI[c]);
      }
    }
    std::vector<std::size_t> contactBounds(threads + 1);
    for (int t = 0; t <= threads; ++t) contactBounds[t] = firstContactWithIAtLeast(grainBounds[t]);
    contactBounds[threads] = nc;
    const ContactOutput& b = m_out;
    const double gx = gravity.x();
    const double gy = gravity.y();
    const double gz = gravity.z();
#pragma omp parallel num_threads(threads)
    {
      const int t = omp_get_thread_num();
      const std::size_t lo = grainBounds[t];
      const std::size_t hi = grainBounds[t + 1];
      for (std::size_t i = lo; i < hi; ++i) {
        const double m = p.mass[i];
        p.fx[i] = m * gx;
        p.fy[i] = m * gy;
        p.fz[i] = m * gz;
        p.tx[i] = 0.0;
        p.ty[i] = 0.0;
        p.tz[i] = 0.0;
      }
      const std::size_t ownFirst = contactBounds[t];
      const std::size_t ownEnd = contactBounds[t + 1];
      // Contacts before this thread's i-range reach its grains through j alone.
      for (std::size_t c = 0; c < ownFirst; ++c) {
        const std::uint32_t j = pairJ[slot[c]];
        if (j >= lo && j < hi) addToPartner(p, b, c, j);
      }
      // Contacts are ordered by i, and a grain's contacts as j (whose i is smaller) all come before its
      // contacts as i: each row's sums are carried in registers from the grain's running total and stored
      // once, the same additions in the same order as adding to memory contact by contact.
      std::size_t c = ownFirst;
      while (c < ownEnd) {
        const std::uint32_t i = contactI[c];
        const double ri = p.radius[i];
        double fx = p.fx[i], fy = p.fy[i], fz = p.fz[i];
        double tx = p.tx[i], ty = p.ty[i], tz = p.tz[i];
        for (; c < ownEnd && contactI[c] == i; ++c) {
          fx += b.fx[c];
          fy += b.fy[c];
          fz += b.fz[c];
          tx -= ri * b.t1[c];
          ty -= ri * b.t2[c];
          tz -= ri * b.t3[c];
          const std::uint32_t j = pairJ[slot[c]];
          if (j >= lo && j < hi) addToPartner(p, b, c, j);
        }
        p.fx[i] = fx;
        p.fy[i] = fy;
        p.fz[i] = fz;
        p.tx[i] = tx;
        p.ty[i] = ty;
        p.tz[i] = tz;
      }
      // Fixed grains get no force (LAMMPS fix freeze); their contact forces are not needed for motion.
      for (std::size_t i = lo; i < hi; ++i) {
        if (p.fixed[i]) {
          p.fx[i] = p.fy[i] = p.fz[i] = 0.0;
          p.tx[i] = p.ty[i] = p.tz[i] = 0.0;
        }
      }
    }
  }

  template <typename T, typename A>
  static std::size_t bytesOf(const std::vector<T, A>& v) {
    return v.capacity() * sizeof(T);
  }

  // Heap bytes held by the backend's arrays (capacities).
  std::size_t heldBytes() const {
    std::size_t b = bytesOf(m_cellOf) + bytesOf(m_permuteScratch) + bytesOf(m_cellStart) + bytesOf(m_rowStart) +
                    bytesOf(m_pairJ) + bytesOf(m_pairImage) + bytesOf(m_holdX) +
                    bytesOf(m_holdY) + bytesOf(m_holdZ) + bytesOf(m_contactSlot) + bytesOf(m_newSlot) +
                    bytesOf(m_shearX) + bytesOf(m_shearY) + bytesOf(m_shearZ) + bytesOf(m_newShearX) + bytesOf(m_auditDamping) +
                    bytesOf(m_auditFx) + bytesOf(m_auditFy) + bytesOf(m_auditFz) +
                    bytesOf(m_newShearY) + bytesOf(m_newShearZ) + bytesOf(m_historyById) + bytesOf(m_carried) +
                    bytesOf(m_order) + bytesOf(m_pendingHistory);
    for (const auto& v : m_threadPairs) b += bytesOf(v);
    for (const auto& v : m_threadImages) b += bytesOf(v);
    for (const auto& v : m_threadSlots) b += bytesOf(v);
    for (const auto& v : m_threadNear) b += bytesOf(v);
    for (const auto& v : m_threadNearI) b += bytesOf(v);
    for (const auto& v : m_threadContactI) b += bytesOf(v);
    b += bytesOf(m_contactI) + bytesOf(m_newContactI);
    b += bytesOf(m_nearHoldX) + bytesOf(m_nearHoldY) + bytesOf(m_nearHoldZ);
    for (const auto* v : {&m_out.fx, &m_out.fy, &m_out.fz, &m_out.t1, &m_out.t2, &m_out.t3}) b += bytesOf(*v);
    return b;
  }

  // Per contact: the force on i and the torque direction t (torque -r_i t on i, -r_j t on j).
  struct ContactOutput {
    Column<double> fx, fy, fz, t1, t2, t3;
    void resize(std::size_t n) {
      for (auto* v : {&fx, &fy, &fz, &t1, &t2, &t3}) {
        resizeWithHeadroom(*v, n);
      }
    }
  };

  // Contact c's force and torque on its second grain j.
  [[gnu::always_inline]] static inline void addToPartner(Particles& p, const ContactOutput& b, std::size_t c,
                                                         std::uint32_t j) {
    const double rj = p.radius[j];
    p.fx[j] -= b.fx[c];
    p.fy[j] -= b.fy[c];
    p.fz[j] -= b.fz[c];
    p.tx[j] -= rj * b.t1[c];
    p.ty[j] -= rj * b.t2[c];
    p.tz[j] -= rj * b.t3[c];
  }

  double m_skin;
  int m_threads;
  bool m_valid = false;
  std::uint64_t m_rebuilds = 0;
  std::uint64_t m_listScans = 0;

  // Cells
  int m_cellsX = 0, m_cellsY = 0, m_cellsZ = 0;
  double m_cellEdgeZ = 1.0;
  Column<std::uint32_t> m_cellOf;
  Column<double> m_permuteScratch;
  Column<std::uint32_t> m_cellStart;

  // Half list (CSR by i), with the periodic image of j
  Column<std::uint32_t> m_rowStart, m_pairJ;
  Column<std::uint8_t> m_pairImage;
  std::vector<Column<std::uint32_t>> m_threadPairs;
  std::size_t m_lastPairCount = 0;
  std::vector<Column<std::uint8_t>> m_threadImages;
  std::array<double, 27> m_imageX{}, m_imageY{}, m_imageZ{};
  Column<float> m_holdX, m_holdY, m_holdZ;  // positions at the last rebuild (floats: 12 B per grain)
  double m_holdScale = 0.0;                      // largest |coordinate| then, for the rounding margin

  // Touching pairs (increasing slots) with their tangential history
  Column<std::uint32_t> m_contactSlot, m_newSlot;
  Column<std::uint32_t> m_contactI, m_newContactI;  // each contact's first grain i (the list is by row)
  std::vector<std::vector<std::uint32_t>> m_threadContactI;
  Column<double> m_shearX, m_shearY, m_shearZ, m_newShearX, m_newShearY, m_newShearZ;
  std::vector<std::vector<std::uint32_t>> m_threadSlots;
  std::vector<std::size_t> m_threadCounts, m_threadOffsets;

  // Near list: the listed pairs closer than r_i + r_j + m_nearGap at its last scan (increasing slots, as
  // many of each thread's buffer as its count), and the positions then (see scanList).
  double m_nearGap;
  bool m_nearValid = false;
  std::vector<std::vector<std::uint32_t>> m_threadNear, m_threadNearI;
  std::vector<std::size_t> m_threadNearCounts;
  Column<float> m_nearHoldX, m_nearHoldY, m_nearHoldZ;
  ContactOutput m_out;
  Column<double> m_auditDamping, m_auditFx, m_auditFy, m_auditFz;
  bool m_audited = false;
  mutable std::vector<double> m_blockSums;

  std::vector<IdHistory> m_historyById;
  std::vector<IndexHistory> m_carried;
  std::vector<std::uint32_t> m_order;  // the last sort: new index k held old index m_order[k]
  std::vector<IdHistory> m_pendingHistory;
};

}  // namespace

std::unique_ptr<ForceBackend> makeVerletBackend(double skin, int threads) {
  return std::make_unique<VerletBackend>(skin, threads);
}

}  // namespace booming::core

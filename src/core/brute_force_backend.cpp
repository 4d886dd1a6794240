// The reference force backend: every pair tested every step (O(N^2)), minimum-image distances, history in a
// map keyed by the ordered pair of ids, the contact law written plainly with Eigen vectors. It shares no
// code with the fast backend, so the two check each other.

#include <cmath>
#include <map>

#include <Eigen/Geometry>

#include "core/contact_laws.hpp"
#include "core/engine.hpp"

namespace booming::core {

namespace {

using Vec = Eigen::Vector3d;

class BruteForceBackend final : public ForceBackend {
 public:
  // The pair's contact force on i (its opposite on j) and the torques -r_i lever on i and -r_j lever on j.
  static void applyToPair(Particles& p, std::size_t i, std::size_t j, const Vec& force, const Vec& lever) {
    const double ri = p.radius[i];
    const double rj = p.radius[j];
    p.fx[i] += force.x();
    p.fy[i] += force.y();
    p.fz[i] += force.z();
    p.fx[j] -= force.x();
    p.fy[j] -= force.y();
    p.fz[j] -= force.z();
    p.tx[i] -= ri * lever.x();
    p.ty[i] -= ri * lever.y();
    p.tz[i] -= ri * lever.z();
    p.tx[j] -= rj * lever.x();
    p.ty[j] -= rj * lever.y();
    p.tz[j] -= rj * lever.z();
  }

  void compute(Particles& p, const Box& box, const ContactParams& k, const Eigen::Vector3d& gravity, double dt,
               bool updateHistory, bool audit) override {
    const std::size_t n = p.size();
    m_audit.clear();
    m_forces.clear();
    m_audited = audit;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec f = p.mass[i] * gravity;
      p.fx[i] = f.x();
      p.fy[i] = f.y();
      p.fz[i] = f.z();
      p.tx[i] = p.ty[i] = p.tz[i] = 0.0;
    }
    std::map<std::pair<std::int64_t, std::int64_t>, Vec> touching;
    m_box = box;
    m_contacts = 0;
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        if (p.fixed[i] && p.fixed[j]) continue;
        const Vec del = separation(p, i, j);
        const double radsum = p.radius[i] + p.radius[j];
        if (del.squaredNorm() >= radsum * radsum) continue;
        ++m_contacts;

        // History of i relative to j, stored under the ordered id pair.
        const bool ordered = p.id[i] < p.id[j];
        const auto key = ordered ? std::make_pair(p.id[i], p.id[j]) : std::make_pair(p.id[j], p.id[i]);
        const auto found = m_history.find(key);
        Vec shear = Vec::Zero();
        if (found != m_history.end()) shear = ordered ? found->second : Vec(-found->second);

        const double r = del.norm();
        const Vec normal = del / r;  // from j to i
        const Vec vi(p.vx[i], p.vy[i], p.vz[i]);
        const Vec vj(p.vx[j], p.vy[j], p.vz[j]);
        const Vec wi(p.wx[i], p.wy[i], p.wz[i]);
        const Vec wj(p.wx[j], p.wy[j], p.wz[j]);
        const double ri = p.radius[i];
        const double rj = p.radius[j];
        double meff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
        if (p.fixed[i]) meff = p.mass[j];
        if (p.fixed[j]) meff = p.mass[i];

        const Vec vr = vi - vj;
        const double vn = vr.dot(normal);
        const Vec vt = vr - vn * normal;
        // Relative tangential velocity of the surfaces at the contact point: the surface of i there moves
        // at v_i + w_i x (-r_i n), that of j at v_j + w_j x (r_j n) (LAMMPS: lever arms are the radii).
        const Vec vtr = vt + normal.cross(ri * wi + rj * wj);
        const double overlap = radsum - r;
        const double reff = ri * rj / radsum;
        const double hertz = tangentialScale(k, overlap, reff);
        // Signed normal force along +normal (repulsive when positive).
        const double fnormal = normalContactForce(k, overlap, vn, reff, meff);

        if (updateHistory) shear += vtr * dt;
        const double shearLength = shear.norm();
        if (updateHistory) shear -= shear.dot(normal) * normal;
        Vec ft = -hertz * (k.kt * shear + meff * k.gammaT * vtr);
        const double limit = k.mu * std::fabs(fnormal);
        const double ftLength = ft.norm();
        if (ftLength > limit) {
          if (shearLength != 0.0) {
            const Vec damping = k.kt > 0.0 ? Vec(meff * k.gammaT * vtr / k.kt) : Vec::Zero();
            shear = (limit / ftLength) * (shear + damping) - damping;
            ft *= limit / ftLength;
          } else {
            ft.setZero();
          }
        }
        touching[key] = ordered ? shear : Vec(-shear);

        if (audit) {
          const double dashpotForce = fnormal - normalContactForce(k, overlap, 0.0, reff, meff);
          m_audit.push_back({i, j, -dashpotForce, ft});
        }
        const Vec force = fnormal * normal + ft;
        m_forces.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j), {del.x(), del.y(), del.z()},
                            {force.x(), force.y(), force.z()}});
        applyToPair(p, i, j, force, normal.cross(ft));
      }
    }
    m_history.swap(touching);
    for (std::size_t i = 0; i < n; ++i) {
      if (p.fixed[i]) {
        p.fx[i] = p.fy[i] = p.fz[i] = 0.0;
        p.tx[i] = p.ty[i] = p.tz[i] = 0.0;
      }
    }
  }

  void contactWork(const Particles& p, const std::vector<double>& u, double dt, ContactWork& work) const override {
    const std::size_t n = p.size();
    work = ContactWork{};
    if (!m_audited) return;
    for (const AuditRecord& a : m_audit) {
      const Vec del = separation(p, a.i, a.j);
      const Vec normal = del.normalized();
      // The step's final velocities (returning Vec, not an Eigen expression of destroyed temporaries).
      const auto velocity = [&](std::size_t k) -> Vec { return Vec(u[k], u[n + k], u[2 * n + k]); };
      const auto spin = [&](std::size_t k) -> Vec { return Vec(u[3 * n + k], u[4 * n + k], u[5 * n + k]); };
      const Vec vr = velocity(a.i) - velocity(a.j);
      const Vec wi = spin(a.i), wj = spin(a.j);
      const double vn = vr.dot(normal);
      const Vec vtr = vr + normal.cross(p.radius[a.i] * wi + p.radius[a.j] * wj);
      work.normalDamping += a.damping * vn * dt;
      work.tangential -= a.tangential.dot(vtr) * dt;
      work.maxOverlap = std::max(work.maxOverlap, p.radius[a.i] + p.radius[a.j] - del.norm());
    }
  }

  void contactForces(const Particles&, std::vector<ContactForce>& out) const override { out = m_forces; }

  std::vector<ContactHistory> history(const Particles&) const override {
    std::vector<ContactHistory> out;
    for (const auto& [key, shear] : m_history) {
      out.push_back({key.first, key.second, {shear.x(), shear.y(), shear.z()}});
    }
    return out;
  }

  void setHistory(const Particles&, const std::vector<ContactHistory>& history) override {
    m_forces.clear();  // the contacts of another state
    m_history.clear();
    for (const auto& h : history) {
      const Vec shear(h.shear[0], h.shear[1], h.shear[2]);
      if (h.idA < h.idB) {
        m_history[{h.idA, h.idB}] = shear;
      } else {
        m_history[{h.idB, h.idA}] = -shear;
      }
    }
  }

  ContactEnergy elasticEnergy(const Particles& p, const ContactParams& k) const override {
    // Recomputed from the positions with the given law (the reference backend: every pair).
    ContactEnergy sum;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        if (p.fixed[i] && p.fixed[j]) continue;
        const Vec del = separation(p, i, j);
        const double radsum = p.radius[i] + p.radius[j];
        if (del.squaredNorm() >= radsum * radsum) continue;
        sum.normal += normalElasticEnergy(k, radsum - del.norm(), p.radius[i] * p.radius[j] / radsum);
      }
    }
    if (tangentialSpringStoresEnergy(k)) {
      for (const auto& [key, shear] : m_history) sum.tangential += 0.5 * k.kt * shear.squaredNorm();
    }
    return sum;
  }

  EngineStats stats() const override {
    EngineStats s;
    s.contacts = m_contacts;
    return s;
  }

 private:
  std::map<std::pair<std::int64_t, std::int64_t>, Vec> m_history;
  std::size_t m_contacts = 0;
  // x_i - x_j by the minimum image in the box of the last force computation.
  Vec separation(const Particles& p, std::size_t i, std::size_t j) const {
    Vec del(p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]);
    del.x() -= m_box.lx * std::round(del.x() / m_box.lx);
    del.y() -= m_box.ly * std::round(del.y() / m_box.ly);
    if (m_box.periodicZ()) del.z() -= m_box.lz * std::round(del.z() / m_box.lz);
    return del;
  }

  Box m_box;
  struct AuditRecord {
    std::size_t i, j;
    double damping;  // the dashpot's force against the normal motion
    Vec tangential;  // the tangential force on i
  };
  std::vector<AuditRecord> m_audit;
  std::vector<ContactForce> m_forces;  // the last pass's contacts
  bool m_audited = false;
};

}  // namespace

std::unique_ptr<ForceBackend> makeBruteForceBackend() { return std::make_unique<BruteForceBackend>(); }

}  // namespace booming::core

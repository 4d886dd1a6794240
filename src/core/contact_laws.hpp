#pragma once
// The normal contact laws, each written once (an evaluator struct in HOOMD-blue's manner) and used by every
// caller: the Verlet backend's vectorised kernel (instantiated per law), the reference backend, the floor,
// the integrated two-body collision and the chain model. Header-only and branch-free inside a law, so that
// the kernel's SIMD loop inlines it.
//
// A law gives, for one contact, the normal force and what the tangential force and the energy ledger need of
// it. The force comes in the form the caller wants, chosen by two factors that are exact in floating point:
//   force = perLength * spring(overlap) - m_eff gamma vnnr * perSpeed
// - the kernel (LAMMPS's `ccel`, force per unit separation along del): perLength = 1/r, vnnr = v_r . del,
//   perSpeed = 1/r^2, term by term as LAMMPS's pair gran/hooke/history and gran/hertz/history;
// - everyone else (the force itself): perLength = perSpeed = 1, vnnr = v_n (negative when approaching).
// Units: stiffness mg/d, damping rate sqrt(g/d) per unit effective mass, lengths d.

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/contact_model.hpp"

namespace booming::core {

// One contact's normal force and the factors its tangential force and the energy ledger use.
struct NormalForce {
  double force = 0.0;            // along the normal, repulsive when positive, in the caller's form (above)
  double dashpot = 0.0;          // the normal dashpot's coefficient: force per unit normal speed
  double tangentialScale = 1.0;  // the factor on the Hooke tangential force kt s + m_eff gamma_t v_t
};

// LAMMPS gran/hooke/history: F_n = kn delta - m_eff gamma_n v_n.
struct HookeLaw {
  static constexpr NormalLaw kLaw = NormalLaw::Hooke;
  // The tangential spring kt s^2 / 2 is a potential energy only when it is not rescaled by the overlap.
  static constexpr bool kTangentialSpringStoresEnergy = true;
  double kn = 0.0;
  double gammaN = 0.0;

  explicit HookeLaw(const ContactParams& c) : kn(c.kn), gammaN(c.gammaN) {}

  NormalForce operator()(double overlap, double /*reff*/, double meff, double vnnr, double perLength,
                         double perSpeed) const {
    const double damp = meff * gammaN * vnnr * perSpeed;
    return {kn * overlap * perLength - damp, meff * gammaN, 1.0};
  }
  double elasticEnergy(double overlap, double /*reff*/) const { return 0.5 * kn * overlap * overlap; }
};

// LAMMPS gran/hertz/history: the Hooke forces (normal and tangential) times sqrt(delta R_eff).
struct HertzLaw {
  static constexpr NormalLaw kLaw = NormalLaw::Hertz;
  static constexpr bool kTangentialSpringStoresEnergy = false;
  double kn = 0.0;
  double gammaN = 0.0;

  explicit HertzLaw(const ContactParams& c) : kn(c.kn), gammaN(c.gammaN) {}

  NormalForce operator()(double overlap, double reff, double meff, double vnnr, double perLength,
                         double perSpeed) const {
    const double damp = meff * gammaN * vnnr * perSpeed;
    const double scale = std::sqrt(overlap * reff);
    return {(kn * overlap * perLength - damp) * scale, meff * gammaN * scale, scale};
  }
  double elasticEnergy(double overlap, double reff) const {
    return 0.4 * kn * std::sqrt(reff * overlap) * overlap * overlap;
  }
};

// A soft surface layer in parallel with a Hertzian core (the paper's closing hypothesis): a linear spring
// ks with its own dashpot g_s from first touch, joined by the Hertz force of the core once the layer is
// compressed by delta_s:
//   F_n = ks delta - m_eff g_s v_n + H(delta - delta_s) sqrt(R_eff dc) (kn dc - m_eff gamma_n v_n),
//   dc = delta - delta_s,
// and the tangential force is the Hooke one scaled by ks/kn + sqrt(R_eff dc) (kt/kn held).
struct SoftHertzLaw {
  static constexpr NormalLaw kLaw = NormalLaw::SoftHertz;
  static constexpr bool kTangentialSpringStoresEnergy = false;
  double kn = 0.0;
  double gammaN = 0.0;
  double softKn = 0.0;
  double softOverlap = 0.0;
  double softGammaN = 0.0;
  double softOverKn = 0.0;

  explicit SoftHertzLaw(const ContactParams& c)
      : kn(c.kn), gammaN(c.gammaN), softKn(c.softKn), softOverlap(c.softOverlap), softGammaN(c.softGammaN),
        softOverKn(c.softKn / c.kn) {}

  NormalForce operator()(double overlap, double reff, double meff, double vnnr, double perLength,
                         double perSpeed) const {
    const double core = std::max(overlap - softOverlap, 0.0);  // 0 before the core is reached: no branch
    const double coreScale = std::sqrt(core * reff);
    const double damp = meff * gammaN * vnnr * perSpeed;
    const double force = softKn * overlap * perLength - meff * softGammaN * vnnr * perSpeed +
                         coreScale * (kn * core * perLength - damp);
    return {force, meff * (softGammaN + coreScale * gammaN), softOverKn + coreScale};
  }
  double elasticEnergy(double overlap, double reff) const {
    const double core = overlap - softOverlap;
    return 0.5 * softKn * overlap * overlap + (core > 0.0 ? 0.4 * kn * std::sqrt(reff * core) * core * core : 0.0);
  }
};

// Calls f with the evaluator of c's law (the one switch over laws; the kernel instantiates per law through it).
template <typename F>
decltype(auto) withContactLaw(const ContactParams& c, F&& f) {
  switch (c.law) {
    case NormalLaw::Hertz:
      return std::forward<F>(f)(HertzLaw(c));
    case NormalLaw::SoftHertz:
      return std::forward<F>(f)(SoftHertzLaw(c));
    case NormalLaw::Hooke:
      break;
  }
  return std::forward<F>(f)(HookeLaw(c));
}

// The normal force of one contact at overlap `overlap` > 0 (d), normal relative velocity `vn` (negative when
// approaching), reduced radius `reff` and effective mass `meff`, along the normal (repulsive when positive).
inline double normalContactForce(const ContactParams& c, double overlap, double vn, double reff, double meff) {
  return withContactLaw(c, [&](const auto& law) { return law(overlap, reff, meff, vn, 1.0, 1.0).force; });
}

// The factor on the Hooke tangential force (kt shear + m_eff gamma_t v_t) at this overlap.
inline double tangentialScale(const ContactParams& c, double overlap, double reff) {
  return withContactLaw(c, [&](const auto& law) { return law(overlap, reff, 1.0, 0.0, 1.0, 1.0).tangentialScale; });
}

// The elastic energy of the normal spring at this overlap (mgd).
inline double normalElasticEnergy(const ContactParams& c, double overlap, double reff) {
  return withContactLaw(c, [&](const auto& law) { return law.elasticEnergy(overlap, reff); });
}

// Whether the tangential springs of this law store potential energy kt s^2 / 2 (Hooke only).
inline bool tangentialSpringStoresEnergy(const ContactParams& c) {
  return withContactLaw(c, [](const auto& law) { return std::decay_t<decltype(law)>::kTangentialSpringStoresEnergy; });
}

}  // namespace booming::core

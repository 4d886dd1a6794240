#include "core/contact_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/contact_laws.hpp"
#include "core/units.hpp"

namespace booming::core {

namespace {

std::string format(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

void requireFinite(double value, const char* name) {
  if (!std::isfinite(value)) {
    throw ParameterError(std::string(name) + " = " + format(value) + " is not a finite number");
  }
}

}  // namespace

double dampingForRestitution(double kn, double restitution, double referenceMass) {
  requireFinite(kn, "kn");
  requireFinite(restitution, "e_n");
  if (kn <= 0.0) {
    throw ParameterError("kn = " + format(kn) + " must be positive (units mg/d; the paper uses 2e4 to 2e6)");
  }
  if (!(restitution > 0.0 && restitution <= 1.0)) {
    throw ParameterError("e_n = " + format(restitution) +
                         " is outside (0, 1]: give a restitution coefficient such as 0.88");
  }
  if (!(referenceMass > 0.0)) {
    throw ParameterError("the reference mass must be positive");
  }
  const double logE = std::log(restitution);
  const double referenceEffectiveMass = referenceMass / 2.0;
  return -2.0 * logE * std::sqrt(kn / referenceEffectiveMass) / std::sqrt(kPi * kPi + logE * logE);
}

double collisionTime(double kn, double gammaN, double effectiveMass) {
  const double omegaSquared = kn / effectiveMass - gammaN * gammaN / 4.0;
  if (!(omegaSquared > 0.0)) {
    throw ParameterError("gamma_n = " + format(gammaN) + " over-damps a contact of stiffness kn = " + format(kn) +
                         ": lower gamma_n below " + format(2.0 * std::sqrt(kn / effectiveMass)));
  }
  return kPi / std::sqrt(omegaSquared);
}

double restitutionOf(double kn, double gammaN, double effectiveMass) {
  return std::exp(-gammaN * collisionTime(kn, gammaN, effectiveMass) / 2.0);
}

ContactParams paperContact(double kn, double restitution, double mu) {
  ContactParams params;
  params.law = NormalLaw::Hooke;
  params.kn = kn;
  params.kt = 2.0 / 7.0 * kn;
  params.gammaN = dampingForRestitution(kn, restitution, 1.0);
  params.gammaT = 0.0;
  params.mu = mu;
  validate(params);
  return params;
}

void validate(const ContactParams& params) {
  requireFinite(params.kn, "kn");
  requireFinite(params.kt, "kt");
  requireFinite(params.gammaN, "gamma_n");
  requireFinite(params.gammaT, "gamma_t");
  requireFinite(params.mu, "mu");
  if (params.kn <= 0.0) {
    throw ParameterError("kn = " + format(params.kn) +
                         " must be positive (units mg/d; the paper uses 2e4 to 2e6)");
  }
  if (params.kt < 0.0) {
    throw ParameterError("kt = " + format(params.kt) + " must not be negative (the paper uses kt = 2 kn / 7)");
  }
  if (params.gammaN < 0.0) {
    throw ParameterError("gamma_n = " + format(params.gammaN) +
                         " must not be negative (give e_n in (0, 1] or gamma_n >= 0)");
  }
  if (params.gammaT < 0.0) {
    throw ParameterError("gamma_t = " + format(params.gammaT) + " must not be negative (the paper uses 0)");
  }
  if (params.mu < 0.0) {
    throw ParameterError("mu = " + format(params.mu) + " must not be negative (the paper uses 0.5)");
  }
  if (params.law == NormalLaw::SoftHertz) {
    requireFinite(params.softKn, "the soft layer's stiffness");
    requireFinite(params.softOverlap, "the soft layer's thickness delta_s");
    requireFinite(params.softGammaN, "the soft layer's damping");
    if (!(params.softKn > 0.0)) {
      throw ParameterError("the soft layer's stiffness contact.soft_kn = " + format(params.softKn) +
                           " must be positive (mg/d; a soft layer is softer than the Hertz core)");
    }
    if (params.softOverlap < 0.0) {
      throw ParameterError("the soft layer's thickness contact.soft_overlap = " + format(params.softOverlap) +
                           " must not be negative (d)");
    }
    if (params.softGammaN < 0.0) throw ParameterError("the soft layer's damping must not be negative");
  }
}

CollisionOutcome simulateCollision(const ContactParams& params, double meff, double reff, double speed) {
  validate(params);
  if (!(meff > 0.0) || !(reff > 0.0) || !(speed > 0.0) || !std::isfinite(speed)) {
    throw ParameterError("a collision needs a positive effective mass, reduced radius and impact speed");
  }
  // Time scale of the stiffest branch at this speed: Hertz t_c = 2.94 delta_max / v with
  // delta_max = (5 m v^2 / (4 kn sqrt R))^{2/5}; a linear spring pi sqrt(m / k).
  double scale = 0.0;
  if (params.law == NormalLaw::Hooke) {
    scale = kPi * std::sqrt(meff / params.kn);
  } else {
    const double hertzMax = std::pow(1.25 * meff * speed * speed / (params.kn * std::sqrt(reff)), 0.4);
    scale = 2.94 * hertzMax / speed;
    if (params.law == NormalLaw::SoftHertz) scale = std::min(scale, kPi * std::sqrt(meff / params.softKn));
  }
  const double h = scale / 4000.0;
  // m delta'' = -F(delta, v_n = -delta').
  const auto acceleration = [&](double overlap, double rate) {
    if (overlap < 0.0) return 0.0;  // an RK4 sub-step past separation
    return -normalContactForce(params, overlap, -rate, reff, meff) / meff;
  };
  // One RK4 step of length `step` from (x, v).
  const auto advance = [&](double x, double v, double step, double& xOut, double& vOut) {
    const double k1x = v, k1v = acceleration(x, v);
    const double k2x = v + 0.5 * step * k1v, k2v = acceleration(x + 0.5 * step * k1x, k2x);
    const double k3x = v + 0.5 * step * k2v, k3v = acceleration(x + 0.5 * step * k2x, k3x);
    const double k4x = v + step * k3v, k4v = acceleration(x + step * k3x, k4x);
    xOut = x + step / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    vOut = v + step / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  };
  double overlap = 0.0, rate = speed, time = 0.0;
  CollisionOutcome out;
  constexpr long kMaxSteps = 50 * 4000;  // 50 times the expected contact time
  for (long step = 0; step < kMaxSteps; ++step) {
    double next = 0.0, nextRate = 0.0;
    advance(overlap, rate, h, next, nextRate);
    if (next <= 0.0) {
      // Separation inside this step: the crossing by Newton's method on partial steps from its start.
      double tau = h * overlap / (overlap - next), x = 0.0, v = 0.0;
      for (int i = 0; i < 4; ++i) {
        advance(overlap, rate, tau, x, v);
        if (v < 0.0) tau = std::clamp(tau - x / v, 0.0, h);
      }
      advance(overlap, rate, tau, x, v);
      out.duration = time + tau;
      out.restitution = -v / speed;
      return out;
    }
    overlap = next;
    rate = nextRate;
    time += h;
    out.maxOverlap = std::max(out.maxOverlap, overlap);
  }
  throw ParameterError("the contact does not release the grains (over-damped): lower the damping gamma_n");
}

double dampingForRestitutionAt(ContactParams params, double restitution, double meff, double reff, double speed) {
  if (!(restitution > 0.0 && restitution <= 1.0)) {
    throw ParameterError("e_n = " + format(restitution) +
                         " is outside (0, 1]: give a restitution coefficient such as 0.88");
  }
  if (params.law == NormalLaw::Hooke) return dampingForRestitution(params.kn, restitution, 2.0 * meff);
  params.gammaN = 0.0;
  if (restitution == 1.0) return 0.0;
  if (simulateCollision(params, meff, reff, speed).restitution <= restitution) {
    throw ParameterError("the soft layer alone already restitutes less than e_n = " + format(restitution) +
                         ": lower its damping or raise e_n");
  }
  // Restitution at gamma_n; an over-damped contact (one that does not release the grains) counts as 0.
  const auto restitutionAt = [&](double gamma) {
    params.gammaN = gamma;
    try {
      return simulateCollision(params, meff, reff, speed).restitution;
    } catch (const ParameterError&) {
      return 0.0;
    }
  };
  // Bracket from the linear gamma_n of the secant stiffness at the undamped impact's deepest overlap
  // (divided by the law's damping factor there), doubled or halved as needed.
  params.gammaN = 0.0;
  const double deepest = std::max(simulateCollision(params, meff, reff, speed).maxOverlap, 1e-300);
  const double factor = tangentialScale(params, deepest, reff);
  double guess = dampingForRestitution(params.kn * factor, restitution, 2.0 * meff) / factor;
  double lo = guess, hi = guess;
  while (restitutionAt(lo) < restitution && lo > 1e-300) lo *= 0.5;
  while (restitutionAt(hi) > restitution) hi *= 2.0;
  for (int i = 0; i < 60 && hi - lo > 1e-9 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (restitutionAt(mid) > restitution ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Material materialPreset(const std::string& name) {
  if (name == "glass") return {"glass", 50e9, 0.2, 2400.0};
  if (name == "quartz") return {"quartz", 94.5e9, 0.074, 2650.0};
  throw ParameterError("unknown material \"" + name + "\": the presets are glass and quartz (or give young, "
                       "poisson and density)");
}

double hertzStiffnessOf(const Material& m, double diameter, double gravity) {
  if (!(m.young > 0.0) || !(m.density > 0.0) || !(m.poisson > -1.0 && m.poisson < 0.5) || !(diameter > 0.0) ||
      !(gravity > 0.0)) {
    throw ParameterError("a material needs E > 0, -1 < nu < 0.5, rho > 0, and the grain diameter d > 0 (m)");
  }
  return 4.0 * m.young / (kPi * (1.0 - m.poisson * m.poisson) * m.density * gravity * diameter);
}

TimeStepChoice chooseTimeStep(const ContactParams& params, double lightestMass, std::optional<double> explicitDt,
                              double stepsPerCollision, double smallestRadius, double impactSpeed) {
  validate(params);
  TimeStepChoice choice;
  choice.collisionTime =
      params.law == NormalLaw::Hooke
          ? collisionTime(params.kn, params.gammaN, lightestMass / 2.0)
          : simulateCollision(params, lightestMass / 2.0, smallestRadius / 2.0, impactSpeed).duration;
  if (explicitDt) {
    requireFinite(*explicitDt, "dt");
    if (!(*explicitDt > 0.0)) {
      throw ParameterError("dt = " + format(*explicitDt) + " must be positive");
    }
    choice.dt = *explicitDt;
  } else {
    requireFinite(stepsPerCollision, "t_c/dt");
    if (!(stepsPerCollision > 0.0)) {
      throw ParameterError("t_c/dt = " + format(stepsPerCollision) + " must be positive");
    }
    choice.dt = choice.collisionTime / stepsPerCollision;
  }
  choice.stepsPerCollision = choice.collisionTime / choice.dt;
  if (choice.stepsPerCollision < kMinStepsPerCollision) {
    throw ParameterError("t_c/dt = " + format(choice.stepsPerCollision) + " is too coarse for kn = " +
                         format(params.kn) + (params.law == NormalLaw::Hooke ? "" : " at an impact speed of " + format(impactSpeed)) + " (t_c = " + format(choice.collisionTime) +
                         "): use t_c/dt >= 20, i.e. dt <= " + format(choice.collisionTime / 20.0));
  }
  if (choice.stepsPerCollision < kWarnStepsPerCollision) {
    choice.warning = "t_c/dt = " + format(choice.stepsPerCollision) +
                     " resolves each collision with few steps; results may be inaccurate (use t_c/dt >= 20)";
  }
  return choice;
}

}  // namespace booming::core

#include "core/contact_model.hpp"

#include <cmath>
#include <sstream>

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
}

TimeStepChoice chooseTimeStep(const ContactParams& params, double lightestMass, std::optional<double> explicitDt,
                              double stepsPerCollision) {
  validate(params);
  TimeStepChoice choice;
  if (params.law == NormalLaw::Hertz) {
    if (!explicitDt || !(*explicitDt > 0.0)) {
      throw ParameterError("Hertzian contacts have no single collision time: give the time step dt explicitly");
    }
    choice.dt = *explicitDt;
    return choice;
  }
  choice.collisionTime = collisionTime(params.kn, params.gammaN, lightestMass / 2.0);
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
                         format(params.kn) + " (t_c = " + format(choice.collisionTime) +
                         "): use t_c/dt >= 20, i.e. dt <= " + format(choice.collisionTime / 20.0));
  }
  if (choice.stepsPerCollision < kWarnStepsPerCollision) {
    choice.warning = "t_c/dt = " + format(choice.stepsPerCollision) +
                     " resolves each collision with few steps; results may be inaccurate (use t_c/dt >= 20)";
  }
  return choice;
}

}  // namespace booming::core

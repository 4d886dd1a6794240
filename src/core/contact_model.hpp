#pragma once
// Contact law parameters and every constant derived from them (gamma_n from e_n, t_c, dt).
// Units: stiffness mg/d, damping rate sqrt(g/d) (per unit effective mass), time sqrt(d/g).

#include <cmath>
#include <optional>
#include <string>

namespace booming::core {

// The normal force laws; each is written once, as an evaluator in contact_laws.hpp.
enum class NormalLaw {
  Hooke,      // LAMMPS gran/hooke/history: F_n = kn delta - m_eff gamma_n v_n
  Hertz,      // LAMMPS gran/hertz/history: the Hooke forces (normal and tangential) times sqrt(delta R_eff)
  SoftHertz,  // a soft surface layer (ks, delta_s, g_s) in parallel with a Hertzian core
};

struct ContactParams {
  NormalLaw law = NormalLaw::Hooke;
  double kn = 2e5;              // normal stiffness, mg/d
  double kt = 2.0 / 7.0 * 2e5;  // tangential stiffness, mg/d
  double gammaN = 0.0;          // normal damping per unit effective mass, sqrt(g/d)
  double gammaT = 0.0;          // tangential damping per unit effective mass, sqrt(g/d)
  double mu = 0.5;              // Coulomb friction coefficient
  // SoftHertz only: the surface layer's stiffness ks (mg/d), its thickness delta_s (d) and damping gs.
  double softKn = 0.0;
  double softOverlap = 0.0;
  double softGammaN = 0.0;
};

// A head-on collision of two grains (reduced radius reff, effective mass meff) meeting at relative speed
// `speed`, integrated numerically (RK4, 4000+ steps per contact) until they separate.
struct CollisionOutcome {
  double duration = 0.0;     // contact time t_c, sqrt(d/g)
  double restitution = 0.0;  // outgoing over incoming speed
  double maxOverlap = 0.0;   // d
};
CollisionOutcome simulateCollision(const ContactParams& params, double meff, double reff, double speed);

// gamma_n that gives the restitution `restitution` to a head-on impact at `speed` (bisection on the
// simulated collision; for Hooke it equals dampingForRestitution). For SoftHertz, gs (params.softGammaN)
// is kept and gamma_n of the core is found.
double dampingForRestitutionAt(ContactParams params, double restitution, double meff, double reff, double speed);

// Young's modulus, Poisson ratio and density of a grain material, SI units.
struct Material {
  std::string name;
  double young = 0.0;    // Pa
  double poisson = 0.0;
  double density = 0.0;  // kg/m^3
};
// glass: the paper's values (E = 50 GPa, nu = 0.2, rho = 2400 kg/m^3);
// quartz: E = 94.5 GPa, nu = 0.074, rho = 2650 kg/m^3 (from the bulk and shear moduli of alpha-quartz,
// K = 37 GPa and G = 44 GPa, Mavko et al., The Rock Physics Handbook).
// Throws ParameterError naming the presets for any other name.
Material materialPreset(const std::string& name);
// The gran/hertz/history kn (F = kn sqrt(R_eff delta) delta) of two spheres of this material, in the units
// mg/d of grains of diameter `diameter` (m) under gravity `gravity` (m/s^2):
//   F = 4/3 E* sqrt(R_eff) delta^{3/2},  E* = E / (2 (1 - nu^2))  =>  kn d / mg = 4 E / (pi (1 - nu^2) rho g d).
double hertzStiffnessOf(const Material& material, double diameter, double gravity = 9.81);

// Validation error with a message that names the parameter and the fix.
struct ParameterError : std::exception {
  explicit ParameterError(std::string message) : m_message(std::move(message)) {}
  const char* what() const noexcept override { return m_message.c_str(); }

 private:
  std::string m_message;
};

// gamma_n (per unit m_eff) that gives the restitution coefficient `restitution` to a head-on collision of
// two grains of mass `referenceMass` each (m_eff = referenceMass / 2):
//   gamma_n = -2 ln(e) sqrt(kn / m_ref) / sqrt(pi^2 + ln^2 e),  m_ref = referenceMass / 2.
// A grain of the same mass hitting a fixed grain (m_eff = referenceMass, so a softer effective spring)
// then restitutes less: about 0.84 for e = 0.88 (restitutionOf(kn, gamma_n, referenceMass)).
// Throws ParameterError unless kn > 0, referenceMass > 0 and 0 < e <= 1.
double dampingForRestitution(double kn, double restitution, double referenceMass = 1.0);

// Duration of a linear spring-dashpot contact whose relative coordinate obeys
//   m_eff delta'' = -kn delta - m_eff gamma_n delta':  t_c = pi / sqrt(kn / m_eff - gamma_n^2 / 4).
// Throws ParameterError when the contact is over-damped (no finite t_c).
double collisionTime(double kn, double gammaN, double effectiveMass);

// Restitution coefficient of the same contact: exp(-gamma_n t_c / 2).
double restitutionOf(double kn, double gammaN, double effectiveMass);

// Paper defaults (kt = 2 kn / 7, gamma_t = 0, mu = 0.5) with gamma_n from e_n for grains of mass 1.
ContactParams paperContact(double kn, double restitution = 0.88, double mu = 0.5);

// Throws ParameterError naming the offending value unless kn > 0, kt >= 0, gammaN >= 0, gammaT >= 0 and
// mu >= 0 (all finite).
void validate(const ContactParams& params);

// Time-step rule shared by every scene: t_c / dt >= 5 is required, >= 20 is recommended, 50 is the default.
inline constexpr double kMinStepsPerCollision = 5.0;
inline constexpr double kWarnStepsPerCollision = 20.0;
inline constexpr double kDefaultStepsPerCollision = 50.0;

struct TimeStepChoice {
  double dt = 0.0;              // sqrt(d/g)
  double collisionTime = 0.0;   // t_c of the lightest pair, sqrt(d/g)
  double stepsPerCollision = 0; // t_c / dt
  std::optional<std::string> warning;  // set when t_c / dt < 20
};

// Impacts at this relative speed (sqrt(gd)) set the collision time of the nonlinear laws, which have no single
// t_c: a Hertzian contact lasts t_c ~ v^{-1/5}, so faster impacts are resolved with fewer steps (a pour's
// impacts at 10 sqrt(gd) get 0.63 of the steps).
inline constexpr double kReferenceImpactSpeed = 1.0;

// Chooses dt = t_c / stepsPerCollision for the lightest pair of mobile grains (m_eff = lightestMass / 2,
// R_eff = smallestRadius / 2), or checks an explicit dt. For Hertz and SoftHertz t_c is that of a head-on
// impact at `impactSpeed`. Throws ParameterError when t_c / dt < 5, with a message naming the fix.
TimeStepChoice chooseTimeStep(const ContactParams& params, double lightestMass,
                              std::optional<double> explicitDt = std::nullopt,
                              double stepsPerCollision = kDefaultStepsPerCollision, double smallestRadius = 0.5,
                              double impactSpeed = kReferenceImpactSpeed);

}  // namespace booming::core

#include <numbers>
#include <gtest/gtest.h>

#include <cmath>

#include "core/contact_laws.hpp"
#include "core/protocol.hpp"

using namespace booming::core;

namespace {

// LAMMPS gran/hertz/history with kt = 2 kn / 7, no damping.
ContactParams hertzContact(double kn) {
  ContactParams c;
  c.law = NormalLaw::Hertz;
  c.kn = kn;
  c.kt = 2.0 / 7.0 * kn;
  return c;
}

}  // namespace

TEST(ContactModel, DampingForRestitutionMatchesTheIssueCheckValues) {
  // kn = 2e5, m = 1: gamma_n = 51.43, t_c = 4.971e-3 (m_ref = m / 2).
  const double gamma = dampingForRestitution(2e5, 0.88, 1.0);
  EXPECT_NEAR(gamma, 51.43, 0.005);
  EXPECT_NEAR(collisionTime(2e5, gamma, 0.5), 4.971e-3, 0.0005e-3);
}

TEST(ContactModel, RestitutionOfInvertsDampingForRestitution) {
  for (double e : {0.1, 0.5, 0.88, 0.99, 1.0}) {
    for (double kn : {2e3, 2e5, 2e7}) {
      const double gamma = dampingForRestitution(kn, e, 1.0);
      EXPECT_NEAR(restitutionOf(kn, gamma, 0.5), e, 1e-12) << "e = " << e << " kn = " << kn;
    }
  }
}

TEST(ContactModel, AFixedPartnerRestitutesLessThanTwoMobileGrains) {
  // m_eff = m against a fixed grain: the paper's e_n = 0.88 becomes about 0.84 (documented in docs/).
  const double gamma = dampingForRestitution(2e5, 0.88, 1.0);
  const double wall = restitutionOf(2e5, gamma, 1.0);
  EXPECT_NEAR(wall, 0.84, 0.01);
  EXPECT_LT(wall, 0.88);
}

TEST(ContactModel, RejectsBadParametersWithMessagesNamingThem) {
  EXPECT_THROW(dampingForRestitution(-1.0, 0.88), ParameterError);
  EXPECT_THROW(dampingForRestitution(2e5, 0.0), ParameterError);
  EXPECT_THROW(dampingForRestitution(2e5, 1.5), ParameterError);
  ContactParams p = paperContact(2e5);
  p.kn = -3.0;
  try {
    validate(p);
    FAIL() << "negative stiffness accepted";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("kn"), std::string::npos) << e.what();
  }
  p = paperContact(2e5);
  p.mu = std::nan("");
  EXPECT_THROW(validate(p), ParameterError);
}

TEST(ContactModel, TimeStepRuleRefusesBelowFiveWarnsBelowTwenty) {
  const ContactParams p = paperContact(2e5);
  const TimeStepChoice byDefault = chooseTimeStep(p, 1.0);
  EXPECT_NEAR(byDefault.stepsPerCollision, 50.0, 1e-9);
  EXPECT_NEAR(byDefault.dt, 4.971e-3 / 50.0, 1e-8);
  EXPECT_FALSE(byDefault.warning.has_value());

  const TimeStepChoice coarse = chooseTimeStep(p, 1.0, byDefault.collisionTime / 10.0);
  ASSERT_TRUE(coarse.warning.has_value());
  EXPECT_NE(coarse.warning->find("t_c/dt"), std::string::npos);

  try {
    chooseTimeStep(p, 1.0, byDefault.collisionTime / 4.0);
    FAIL() << "t_c/dt = 4 accepted";
  } catch (const ParameterError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("too coarse"), std::string::npos) << message;
    EXPECT_NE(message.find("t_c/dt >= 20"), std::string::npos) << message;
  }
  // The lightest pair sets t_c: lighter grains need smaller steps.
  EXPECT_LT(chooseTimeStep(p, 0.5).dt, byDefault.dt);
}

// --- nonlinear laws: the numerical head-on collision against closed forms --------------------------------

TEST(ContactModel, SimulatedCollisionOfTheLinearLawIsTheDampedOscillator) {
  for (double e : {0.5, 0.88, 1.0}) {
    const ContactParams c = paperContact(2e5, e);
    const CollisionOutcome o = simulateCollision(c, 0.5, 0.25, 1.0);
    EXPECT_NEAR(o.duration, collisionTime(c.kn, c.gammaN, 0.5), 1e-6 * o.duration) << "e " << e;
    EXPECT_NEAR(o.restitution, e, 1e-6) << "e " << e;
  }
}

TEST(ContactModel, UndampedHertzCollisionMatchesTheHertzImpactFormulas) {
  // m x'' = -k x^{3/2} (k = kn sqrt(R_eff)): x_max = (5 m v^2 / (4 k))^{2/5}, t_c = 2.9432 x_max / v
  // (Johnson, Contact Mechanics, ch. 11), so t_c ~ kn^{-2/5} v^{-1/5}.
  for (double kn : {1e7, 1.4e10}) {
    for (double v : {0.1, 1.0, 10.0}) {
      ContactParams c = hertzContact(kn);
      const CollisionOutcome o = simulateCollision(c, 0.5, 0.25, v);
      const double xmax = std::pow(1.25 * 0.5 * v * v / (kn * 0.5), 0.4);
      EXPECT_NEAR(o.maxOverlap, xmax, 1e-6 * xmax);
      EXPECT_NEAR(o.duration, 2.9432 * xmax / v, 2e-4 * o.duration) << "kn " << kn << " v " << v;
      EXPECT_NEAR(o.restitution, 1.0, 1e-6);
    }
  }
}

TEST(ContactModel, HertzDampingGivesTheRestitutionAtTheStatedImpactSpeedOnly) {
  ContactParams c = hertzContact(1e9);
  c.gammaN = dampingForRestitutionAt(c, 0.88, 0.5, 0.25, 1.0);
  EXPECT_NEAR(simulateCollision(c, 0.5, 0.25, 1.0).restitution, 0.88, 1e-6);
  // LAMMPS's Hertz dashpot (sqrt(delta R) m gamma v_n) dissipates a fraction that grows with the impact speed
  // (the damping ratio scales as v^{1/5}): slower impacts restitute more.
  EXPECT_GT(simulateCollision(c, 0.5, 0.25, 0.1).restitution, 0.89);
  EXPECT_LT(simulateCollision(c, 0.5, 0.25, 10.0).restitution, 0.87);
}

TEST(ContactModel, SoftLayerIsLinearWithinTheLayerAndJoinsHertzContinuouslyBeyond) {
  ContactParams c = hertzContact(1e9);
  c.law = NormalLaw::SoftHertz;
  c.softKn = 2e4;
  c.softGammaN = dampingForRestitution(c.softKn, 0.88, 1.0);
  // A layer thicker than the impact's overlap: the collision is the linear one of stiffness ks.
  c.softOverlap = 0.1;
  CollisionOutcome o = simulateCollision(c, 0.5, 0.25, 1.0);
  EXPECT_LT(o.maxOverlap, c.softOverlap);
  EXPECT_NEAR(o.duration, collisionTime(c.softKn, c.softGammaN, 0.5), 1e-6 * o.duration);
  EXPECT_NEAR(o.restitution, 0.88, 1e-6);
  // A thin layer: the core stiffens the contact, so it is shorter; the force is continuous at delta_s and the
  // stiffness never drops.
  c.softOverlap = 1e-3;
  o = simulateCollision(c, 0.5, 0.25, 1.0);
  EXPECT_GT(o.maxOverlap, c.softOverlap);
  EXPECT_LT(o.duration, 0.5 * collisionTime(c.softKn, c.softGammaN, 0.5));
  const double below = normalContactForce(c, c.softOverlap * (1.0 - 1e-9), 0.0, 0.25, 0.5);
  const double above = normalContactForce(c, c.softOverlap * (1.0 + 1e-9), 0.0, 0.25, 0.5);
  EXPECT_NEAR(below, above, 1e-6 * above);
  double previous = 0.0;
  for (double x = 1e-5; x < 1e-2; x *= 1.1) {
    const double stiffness = (normalContactForce(c, x * 1.001, 0.0, 0.25, 0.5) - normalContactForce(c, x, 0.0, 0.25, 0.5)) / (x * 0.001);
    EXPECT_GE(stiffness, previous * (1.0 - 1e-3)) << "overlap " << x;
    previous = stiffness;
  }
  // Its elastic energy is the work of its elastic force.
  double work = 0.0;
  const double x1 = 5e-3;
  for (int i = 0; i < 100000; ++i) {
    const double x = (i + 0.5) * x1 / 100000;
    work += normalContactForce(c, x, 0.0, 0.25, 0.5) * x1 / 100000;
  }
  EXPECT_NEAR(normalElasticEnergy(c, x1, 0.25), work, 1e-6 * work);
}

TEST(ContactModel, MaterialStiffnessIsTheHertzLawInTheUnitsOfTheGrains) {
  // F = 4/3 E* sqrt(R_eff) delta^{3/2} in SI, E* = E / (2 (1 - nu^2)), R_eff = d / 4, against the engine's
  // F / (mg) = kn sqrt(R_eff/d delta/d) delta/d for one overlap.
  const Material glass = materialPreset("glass");
  EXPECT_EQ(glass.young, 50e9);
  const double d = 200e-6, g = 9.81, delta = 1e-8;
  const double mass = glass.density * std::numbers::pi / 6.0 * d * d * d;
  const double estar = glass.young / (2.0 * (1.0 - glass.poisson * glass.poisson));
  const double force = 4.0 / 3.0 * estar * std::sqrt(d / 4.0) * std::pow(delta, 1.5);
  const double kn = hertzStiffnessOf(glass, d, g);
  EXPECT_NEAR(kn * std::sqrt(0.25 * delta / d) * delta / d, force / (mass * g), 1e-9 * force / (mass * g));
  EXPECT_NEAR(kn, 1.408e10, 0.001e10);
  // Quartz is stiffer; smaller grains are stiffer in these units (kn ~ 1/d).
  EXPECT_GT(hertzStiffnessOf(materialPreset("quartz"), d, g), kn);
  EXPECT_NEAR(hertzStiffnessOf(glass, d / 2, g), 2.0 * kn, 1e-9 * kn);
  EXPECT_THROW(materialPreset("granite"), ParameterError);
}

TEST(ContactModel, NonlinearLawsGetTheirStepFromTheImpactAndTheSameStepRule) {
  ContactParams c = hertzContact(1e9);
  const TimeStepChoice choice = chooseTimeStep(c, 1.0);
  EXPECT_NEAR(choice.collisionTime, simulateCollision(c, 0.5, 0.25, 1.0).duration, 1e-12);
  EXPECT_NEAR(choice.stepsPerCollision, 50.0, 1e-9);
  // Faster impacts are shorter: at 10 sqrt(gd), t_c is 10^{-1/5} of it.
  EXPECT_NEAR(chooseTimeStep(c, 1.0, std::nullopt, 50.0, 0.5, 10.0).collisionTime, choice.collisionTime * std::pow(10.0, -0.2),
              1e-3 * choice.collisionTime);
  EXPECT_TRUE(chooseTimeStep(c, 1.0, choice.collisionTime / 10.0).warning.has_value());
  EXPECT_THROW(chooseTimeStep(c, 1.0, choice.collisionTime / 4.0), ParameterError);
}

TEST(ChainModel, HertzChainScalesAsKnToTheThirdAndDepthToMinusFiveSixths) {
  // Contact j carries j mg: its Hertz stiffness ~ (kn^2 j)^{1/3}, so the chain's mode ~ kn^{1/3} nL^{-5/6}
  // (the paper's argument), approached from above as the top contacts' softness matters less.
  ContactParams c = hertzContact(1e7);
  const double f40 = chainModeFrequency(c, 40.0);
  ContactParams stiffer = c;
  stiffer.kn = 1e9;
  EXPECT_NEAR(chainModeFrequency(stiffer, 40.0) / f40, std::pow(100.0, 1.0 / 3.0), 1e-6);
  const double slope = std::log(chainModeFrequency(c, 640.0) / chainModeFrequency(c, 320.0)) / std::log(2.0);
  EXPECT_NEAR(slope, -5.0 / 6.0, 0.005);
  // The linear law's chain is the closed form; a soft layer thicker than every overlap is a uniform discrete
  // chain, whose lowest mode is known exactly: omega = 2 sqrt(k) sin(pi / (2 (2 N + 1))).
  EXPECT_DOUBLE_EQ(chainModeFrequency(paperContact(2e5), 40.0), std::sqrt(2e5) / 160.0);
  ContactParams soft = c;
  soft.law = NormalLaw::SoftHertz;
  soft.softKn = 2e4;
  soft.softOverlap = 0.5;
  const double uniform = std::sqrt(2e4) / std::numbers::pi * std::sin(std::numbers::pi / (2.0 * 81.0));
  EXPECT_NEAR(chainModeFrequency(soft, 40.0), uniform, 1e-9 * uniform);
  // A thinner layer lets the Hertz core carry the deep contacts: the bed rings higher, up to the Hertz chain.
  soft.softOverlap = 1e-3;
  const double thin = chainModeFrequency(soft, 40.0);
  EXPECT_GT(thin, std::sqrt(2e4) / 160.0 * 1.2);
  soft.softOverlap = 0.0;
  EXPECT_GT(chainModeFrequency(soft, 40.0), thin);
  EXPECT_GT(chainModeFrequency(soft, 40.0), f40);
}

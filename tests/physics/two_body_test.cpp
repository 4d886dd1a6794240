// Two-grain collisions against the analytic damped oscillator m_eff delta'' = -kn delta - m_eff gamma_n delta'.

#include <gtest/gtest.h>

#include <cmath>

#include "core/engine.hpp"
#include "core/units.hpp"

using namespace booming::core;

namespace {

struct Collision {
  double restitution = 0.0;  // |v_n after| / |v_n before|
  double duration = 0.0;     // time with overlap > 0, sqrt(d/g)
  double normalImpulse = 0.0;
  double tangentialImpulse = 0.0;
  double worstCoulombRatio = 0.0;  // max over steps of |f_t| / (mu |f_n|)
};

Collision collideWithStep(const ContactParams& contact, double dt, double spin, NeighborMethod backend);

// Grain 1 at x = 5 - 0.5 - gap moving +x at v/2, grain 2 mirrored; optional spins about y of +/- w give the
// surfaces a relative tangential (z) velocity 2 r w at the contact without translation.
Collision collide(const ContactParams& contact, double stepsPerCollision, double spin, NeighborMethod backend) {
  return collideWithStep(contact, collisionTime(contact.kn, contact.gammaN, 0.5) / stepsPerCollision, spin, backend);
}

Collision collideWithStep(const ContactParams& contact, double dt, double spin, NeighborMethod backend) {
  Box box{10.0, 10.0, 10.0};
  Particles p;
  const double gap = 1e-3;
  p.add(1, 5.0 - 0.5 - gap / 2, 5.0, 5.0, 0.5, 1.0, false);
  p.add(2, 5.0 + 0.5 + gap / 2, 5.0, 5.0, 0.5, 1.0, false);
  p.vx[0] = 0.5;
  p.vx[1] = -0.5;
  p.wy[0] = spin;
  p.wy[1] = spin;
  EngineConfig config;
  config.contact = contact;
  config.gravity.setZero();
  config.dt = dt;
  config.skin = 0.05;
  config.neighbors = backend;
  Engine engine(p, box, config);
  engine.setup();
  auto grain1 = [&]() -> std::size_t { return engine.particles().id[0] == 1 ? 0 : 1; };
  const double vx0 = 0.5;
  const double vz0 = engine.particles().vz[grain1()];
  Collision out;
  int inContact = 0;
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    engine.run(1);
    const Particles& q = engine.particles();
    const double separation = std::fabs(q.x[1] - q.x[0]);
    const bool touching = separation < 1.0;
    if (touching) {
      ++inContact;
      touched = true;
      const std::size_t i = grain1();
      const std::size_t j = 1 - i;
      // Split the force on grain 1 along the current normal (positions are those the force was computed at).
      const Eigen::Vector3d n =
          Eigen::Vector3d(q.x[i] - q.x[j], q.y[i] - q.y[j], q.z[i] - q.z[j]).normalized();
      const Eigen::Vector3d f(q.fx[i], q.fy[i], q.fz[i]);
      const double fn = std::fabs(f.dot(n));
      const double ft = (f - f.dot(n) * n).norm();
      if (contact.mu > 0 && fn > 0) out.worstCoulombRatio = std::max(out.worstCoulombRatio, ft / (contact.mu * fn));
    }
    if (touched && !touching) break;
  }
  const std::size_t i = grain1();
  const Particles& q = engine.particles();
  out.restitution = std::fabs(q.vx[1] - q.vx[0]) / (2.0 * vx0);
  out.duration = inContact * config.dt;
  out.normalImpulse = std::fabs(q.vx[i] - vx0);  // mass 1
  out.tangentialImpulse = std::fabs(q.vz[i] - vz0);
  return out;
}

// Every two-body test runs on both force backends: the fast Verlet kernel and the reference (every pair every
// step), which share the contact laws (core/contact_laws.hpp) but not their neighbour search or bookkeeping.
class TwoBody : public ::testing::TestWithParam<NeighborMethod> {};

}  // namespace

TEST_P(TwoBody, HeadOnRestitutionAndContactTimeMatchTheDampedOscillator) {
  for (double kn : {2e4, 2e6}) {
    for (double e : {0.5, 0.88, 0.99}) {
      ContactParams contact = paperContact(kn, e, 0.5);
      const Collision c = collide(contact, 200.0, 0.0, GetParam());
      const double tc = collisionTime(kn, contact.gammaN, 0.5);
      EXPECT_NEAR(c.restitution, e, 0.005 * e) << "kn " << kn << " e " << e;
      EXPECT_NEAR(c.duration, tc, 0.01 * tc) << "kn " << kn << " e " << e;
    }
  }
}

TEST_P(TwoBody, HertzAndSoftLayerCollisionsInTheEngineMatchTheIntegratedContactLaw) {
  // The engine (velocity Verlet, the vectorised kernel) against an independent RK4 integration of the same
  // normal law (core::simulateCollision), for Hertz and for a soft layer thinner than the impact's overlap.
  ContactParams hertz;
  hertz.law = NormalLaw::Hertz;
  hertz.kn = 1e8;
  hertz.kt = 2.0 / 7.0 * hertz.kn;
  hertz.mu = 0.5;
  hertz.gammaN = dampingForRestitutionAt(hertz, 0.88, 0.5, 0.25, 1.0);
  ContactParams soft = hertz;
  soft.law = NormalLaw::SoftHertz;
  soft.softKn = 2e4;
  soft.softGammaN = dampingForRestitution(soft.softKn, 0.88, 1.0);
  soft.softOverlap = 2e-3;
  for (const ContactParams& c : {hertz, soft}) {
    const CollisionOutcome expected = simulateCollision(c, 0.5, 0.25, 1.0);
    const Collision got = collideWithStep(c, expected.duration / 200.0, 0.0, GetParam());
    EXPECT_NEAR(got.restitution, expected.restitution, 0.003 * expected.restitution);
    EXPECT_NEAR(got.duration, expected.duration, 0.01 * expected.duration);
  }
  EXPECT_NEAR(simulateCollision(hertz, 0.5, 0.25, 1.0).restitution, 0.88, 1e-6);
  EXPECT_GT(simulateCollision(soft, 0.5, 0.25, 1.0).maxOverlap, soft.softOverlap);
}

TEST_P(TwoBody, ObliqueSlidingImpulseRatioMatchesTheCoulombLawOnTheWholeNormalForce) {
  // With slip at the contact throughout, |f_t| = mu |f_n(t)| at every instant, where f_n includes the
  // dashpot and turns attractive near the end. So J_t / J_n = mu * int |f_n| dt / int f_n dt, slightly
  // above mu. Both integrals are evaluated here from the analytic solution
  //   delta(t) = v0 / w e^{-g t / 2} sin(w t),  f_n = m_eff (w0^2 delta + g delta'),  0 <= t <= pi / w.
  for (double kn : {2e5, 2e6}) {
    const double e = 0.5;  // strong damping: a clearly visible attractive phase
    const double mu = 0.5;
    ContactParams contact = paperContact(kn, e, mu);
    const double meff = 0.5;
    const double g = contact.gammaN;
    const double w0sq = kn / meff;
    const double w = std::sqrt(w0sq - g * g / 4.0);
    const double v0 = 1.0;
    double integralAbs = 0.0;
    double integral = 0.0;
    const int n = 200000;
    const double h = kPi / w / n;
    for (int k = 0; k < n; ++k) {
      const double t = (k + 0.5) * h;
      const double decay = std::exp(-g * t / 2.0);
      const double delta = v0 / w * decay * std::sin(w * t);
      const double rate = v0 * decay * (std::cos(w * t) - g / (2.0 * w) * std::sin(w * t));
      const double fn = meff * (w0sq * delta + g * rate);
      integralAbs += std::fabs(fn) * h;
      integral += fn * h;
    }
    const double expected = mu * integralAbs / integral;
    ASSERT_GT(expected, mu * 1.01);  // the attractive phase matters at e = 0.5

    // Spin w = 40: relative surface speed 40 d sqrt(g/d) against v_n = 1 (ratio 40, sliding throughout).
    const Collision c = collide(contact, 200.0, 40.0, GetParam());
    const double ratio = c.tangentialImpulse / c.normalImpulse;
    EXPECT_NEAR(ratio, expected, 0.005 * expected) << "kn " << kn;
    EXPECT_LE(c.worstCoulombRatio, 1.0 + 1e-12) << "kn " << kn;
    EXPECT_GT(c.worstCoulombRatio, 0.999) << "kn " << kn;  // it did saturate
  }
}

TEST_P(TwoBody, CoulombLimitHoldsAndStickingContactsStayBelowIt) {
  // Slow slip: the tangential spring holds the contact (|f_t| < mu |f_n|) for part of the collision.
  ContactParams contact = paperContact(2e5, 0.88, 0.5);
  const Collision c = collide(contact, 200.0, 0.2, GetParam());
  EXPECT_LE(c.worstCoulombRatio, 1.0 + 1e-12);
  EXPECT_GT(c.tangentialImpulse, 0.0);
  EXPECT_LT(c.tangentialImpulse / c.normalImpulse, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Backends, TwoBody, ::testing::Values(NeighborMethod::VerletList, NeighborMethod::BruteForce),
                         [](const ::testing::TestParamInfo<NeighborMethod>& p) {
                           return p.param == NeighborMethod::VerletList ? "Verlet" : "Reference";
                         });

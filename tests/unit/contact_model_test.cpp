#include <gtest/gtest.h>

#include <cmath>

#include "core/contact_model.hpp"

using namespace booming::core;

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

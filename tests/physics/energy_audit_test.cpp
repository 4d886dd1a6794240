// The energy audit: on LAMMPS's flowing chute (32000 grains at 26 degrees, damped, frictional, sliding),
// gravity's work equals the change of kinetic and stored energy plus what the dashpots and the tangential
// forces took, every term measured on its own; the residual is the integrator's and shrinks as dt^2.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "core/contact_model.hpp"
#include "core/engine.hpp"
#include "core/presets.hpp"
#include "io/lammps_data.hpp"

using namespace booming;
namespace fs = std::filesystem;

namespace {

core::EnergyLedger auditChute(core::NormalLaw law, double dtScale, std::int64_t steps, int threads = 2) {
  const fs::path dir = fs::path(BOOMING_TEST_DATA) / "lammps-chute";
  io::LammpsData data = io::readLammpsData(dir / "data.chute.gz", {2});
  core::EngineConfig config = core::lammpsChuteBenchmark(law, threads);
  config.dt *= dtScale;
  config.energyAudit = true;
  core::Engine engine(std::move(data.particles), data.box, config);
  engine.run(steps);
  return engine.energyLedger();
}

}  // namespace

TEST(EnergyAudit, ChuteFlowBalanceClosesAndEveryTermIsAtWork) {
  for (core::NormalLaw law : {core::NormalLaw::Hooke, core::NormalLaw::Hertz}) {
    const core::EnergyLedger l = auditChute(law, 1.0, 2000);
    const double residual = l.residual() / l.throughput();
    std::printf("law %d: gravity %.6g, parameters %.3g, kinetic %.6g - start %.6g, normal elastic %.6g, dashpots %.6g, "
                "tangential %.6g (springs now %.4g), residual %.3e of %.6g\n",
                static_cast<int>(law), l.gravity, l.parameters, l.kinetic, l.start, l.normalElastic, l.normalDamping,
                l.tangential, l.tangentialElastic, residual, l.throughput());
    EXPECT_GT(l.gravity, 0.0);
    // The flow dissipates in both channels (Hertz's dashpot, scaled by sqrt(delta R), is weak here).
    EXPECT_GT(l.normalDamping, (law == core::NormalLaw::Hooke ? 0.05 : 0.005) * l.gravity);
    EXPECT_GT(l.tangential, 0.1 * l.gravity);
    EXPECT_LT(std::abs(residual), 5e-4) << "law " << static_cast<int>(law);
    EXPECT_GT(l.maxOverlap, 0.0);
    EXPECT_LT(l.maxOverlap, 0.05);
  }
}

// The two-grain ledger runs on both force backends (the fast kernel and the reference share the laws only).
class EnergyAuditOfTwoGrains : public ::testing::TestWithParam<core::NeighborMethod> {};

TEST_P(EnergyAuditOfTwoGrains, ResidualIsTheIntegratorsAndShrinksAsDtSquared) {
  // An oblique, spinning, damped, sliding collision of two grains (not chaotic, unlike a bed): the balance's
  // residual after the collision falls about 4 times when dt halves.
  const auto residualAt = [backend = GetParam()](double stepsPerCollision) {
    core::Particles p;
    p.add(1, 4.45, 5.0, 5.0, 0.5, 1.0, false);
    p.add(2, 5.55, 5.0, 5.3, 0.5, 1.0, false);
    p.vx[0] = 1.0;
    p.vx[1] = -1.0;
    p.wy[0] = 3.0;
    core::EngineConfig config;
    config.contact = core::paperContact(2e4, 0.7, 0.5);
    config.gravity = Eigen::Vector3d(0.0, 0.0, -1.0);
    const double tc = core::collisionTime(config.contact.kn, config.contact.gammaN, 0.5);
    config.dt = tc / stepsPerCollision;
    config.skin = 0.05;
    config.neighbors = backend;
    config.energyAudit = true;
    core::Engine engine(p, core::Box{10.0, 10.0, 10.0}, config);
    engine.run(static_cast<std::int64_t>(std::llround(0.2 / config.dt)));
    const core::EnergyLedger l = engine.energyLedger();
    EXPECT_GT(l.normalDamping, 0.01);
    EXPECT_GT(l.tangential, 0.01);
    return l.residual();
  };
  // Contacts open and close between steps, so single halvings scatter; the slope over 16x in dt is the
  // order (about 1.8 measured: second order).
  std::vector<double> lx, ly;
  for (double steps : {20.0, 40.0, 80.0, 160.0, 320.0}) {
    lx.push_back(std::log(1.0 / steps));
    ly.push_back(std::log(std::abs(residualAt(steps))));
    std::printf("t_c/dt = %g: residual %.4e\n", steps, std::exp(ly.back()));
  }
  double mx = 0, my = 0, sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < lx.size(); ++k) mx += lx[k] / lx.size(), my += ly[k] / ly.size();
  for (std::size_t k = 0; k < lx.size(); ++k) sxy += (lx[k] - mx) * (ly[k] - my), sxx += (lx[k] - mx) * (lx[k] - mx);
  EXPECT_GT(sxy / sxx, 1.5);
  EXPECT_LT(std::abs(residualAt(50.0)), 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Backends, EnergyAuditOfTwoGrains,
                         ::testing::Values(core::NeighborMethod::VerletList, core::NeighborMethod::BruteForce),
                         [](const ::testing::TestParamInfo<core::NeighborMethod>& p) {
                           return p.param == core::NeighborMethod::VerletList ? "Verlet" : "Reference";
                         });

TEST(EnergyAudit, LedgerDoesNotChangeTheTrajectoryOrDependOnThreads) {
  const fs::path dir = fs::path(BOOMING_TEST_DATA) / "lammps-chute";
  io::LammpsData data = io::readLammpsData(dir / "data.chute.gz", {2});
  core::EngineConfig config = core::lammpsChuteBenchmark(core::NormalLaw::Hooke, 2);
  core::Engine plain(data.particles, data.box, config);
  config.energyAudit = true;
  core::Engine audited(data.particles, data.box, config);
  config.threads = 1;
  core::Engine single(data.particles, data.box, config);
  plain.run(200);
  audited.run(200);
  single.run(200);
  for (std::size_t i = 0; i < plain.particles().size(); ++i) {
    ASSERT_EQ(plain.particles().vx[i], audited.particles().vx[i]);
    ASSERT_EQ(plain.particles().z[i], audited.particles().z[i]);
  }
  EXPECT_EQ(audited.energyLedger().normalDamping, single.energyLedger().normalDamping);
  EXPECT_EQ(audited.energyLedger().tangential, single.energyLedger().tangential);
  EXPECT_EQ(audited.energyLedger().gravity, single.energyLedger().gravity);
}

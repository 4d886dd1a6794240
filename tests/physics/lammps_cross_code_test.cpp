// Grain by grain against LAMMPS: the LAMMPS granular chute benchmark state (32000 grains), 100 steps,
// against LAMMPS's own dump of every grain (tests/data/lammps-chute/README.md has the conventions).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include "core/engine.hpp"
#include "core/presets.hpp"
#include "io/lammps_data.hpp"

using namespace booming;
namespace fs = std::filesystem;

namespace {

struct Agreement {
  double velocity = 0.0;
  double angular = 0.0;
  double position = 0.0;
  double keTranslational = 0.0;
  double keRotational = 0.0;
};

Agreement runAgainstLammps(core::NormalLaw law, const std::string& dumpName, int threads) {
  const fs::path dir = fs::path(BOOMING_TEST_DATA) / "lammps-chute";
  io::LammpsData data = io::readLammpsData(dir / "data.chute.gz", {2});
  core::Engine engine(std::move(data.particles), data.box, core::lammpsChuteBenchmark(law, threads));
  engine.run(100);
  EXPECT_GE(engine.stats().rebuilds, 2u);  // rebuilds with history happened within the 100 steps

  const io::DumpFrame dump = io::readLammpsDump(dir / dumpName);
  EXPECT_EQ(dump.step, 100);
  const int cid = dump.column("id"), cx = dump.column("x"), cy = dump.column("y"), cz = dump.column("z");
  const int cvx = dump.column("vx"), cvy = dump.column("vy"), cvz = dump.column("vz");
  const int cwx = dump.column("omegax"), cwy = dump.column("omegay"), cwz = dump.column("omegaz");
  std::map<std::int64_t, std::size_t> row;
  for (std::size_t r = 0; r < dump.values.size(); ++r) row[static_cast<std::int64_t>(dump.values[r][cid])] = r;
  const core::Particles& p = engine.particles();
  EXPECT_EQ(row.size(), p.size());
  Agreement a;
  double keT = 0.0, keR = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& v = dump.values[row.at(p.id[i])];
    const double lx = engine.box().lx, ly = engine.box().ly;
    auto periodic = [](double d, double l) { return d - l * std::round(d / l); };
    a.position = std::max({a.position, std::fabs(periodic(p.x[i] - v[cx], lx)), std::fabs(periodic(p.y[i] - v[cy], ly)),
                           std::fabs(p.z[i] - v[cz])});
    a.velocity = std::max({a.velocity, std::fabs(p.vx[i] - v[cvx]), std::fabs(p.vy[i] - v[cvy]), std::fabs(p.vz[i] - v[cvz])});
    a.angular = std::max({a.angular, std::fabs(p.wx[i] - v[cwx]), std::fabs(p.wy[i] - v[cwy]), std::fabs(p.wz[i] - v[cwz])});
    keT += 0.5 * p.mass[i] * (v[cvx] * v[cvx] + v[cvy] * v[cvy] + v[cvz] * v[cvz]);
    keR += 0.5 * 0.4 * p.mass[i] * p.radius[i] * p.radius[i] * (v[cwx] * v[cwx] + v[cwy] * v[cwy] + v[cwz] * v[cwz]);
  }
  a.keTranslational = std::fabs(engine.translationalKineticEnergy() - keT) / keT;
  a.keRotational = std::fabs(engine.rotationalKineticEnergy() - keR) / keR;
  return a;
}

}  // namespace

TEST(LammpsCrossCode, HookeChuteAfter100StepsMatchesLammpsGrainByGrain) {
  const Agreement a = runAgainstLammps(core::NormalLaw::Hooke, "step100.dump.gz", 2);
  EXPECT_LT(a.velocity, 1e-8);
  EXPECT_LT(a.angular, 1e-7);
  EXPECT_LT(a.position, 1e-8);
  EXPECT_LT(a.keTranslational, 1e-7);
  EXPECT_LT(a.keRotational, 1e-5);
}

TEST(LammpsCrossCode, HookeTotalsMatchThePublishedLammpsThermoOutput) {
  // LAMMPS printed 784292.08 and 1571.0968 at step 100 (README beside the data).
  const fs::path dir = fs::path(BOOMING_TEST_DATA) / "lammps-chute";
  io::LammpsData data = io::readLammpsData(dir / "data.chute.gz", {2});
  core::Engine engine(std::move(data.particles), data.box, core::lammpsChuteBenchmark(core::NormalLaw::Hooke, 1));
  EXPECT_NEAR(engine.translationalKineticEnergy(), 784139.13, 0.01);
  EXPECT_NEAR(engine.rotationalKineticEnergy(), 1601.1263, 0.0001);
  engine.run(100);
  EXPECT_NEAR(engine.translationalKineticEnergy(), 784292.08, 0.01);
  EXPECT_NEAR(engine.rotationalKineticEnergy(), 1571.0968, 0.0001);
}

TEST(LammpsCrossCode, HertzChuteAfter100StepsMatchesLammpsGrainByGrain) {
  const Agreement a = runAgainstLammps(core::NormalLaw::Hertz, "hertz-step100.dump.gz", 2);
  EXPECT_LT(a.velocity, 1e-8);
  EXPECT_LT(a.angular, 1e-7);
  EXPECT_LT(a.position, 1e-8);
  EXPECT_LT(a.keTranslational, 1e-7);
  EXPECT_LT(a.keRotational, 1e-5);
}

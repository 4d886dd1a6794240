// booming run-data: a LAMMPS data file run with LAMMPS-style parameters, as LAMMPS's chute benchmark runs it
// (the cross-code workload of bench/).

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include "app/commands/commands.hpp"
#include "core/engine.hpp"
#include "core/protocol.hpp"
#include "io/lammps_data.hpp"
#include "run/progress.hpp"

namespace booming::app::commands {

namespace fs = std::filesystem;

namespace {

struct DataRunOptions {
  fs::path data;
  std::int64_t steps = 100;
  double kn = 2e5;
  std::optional<double> kt;
  double gammaN = 50.0;
  double gammaT = 0.0;
  double mu = 0.5;
  double theta = 26.0;
  double dt = 1e-4;
  double skin = core::EngineConfig{}.skin;
  std::vector<int> fixedTypes{2};
  std::string law = "hooke";
  fs::path output;
  bool force = false;
  bool energyAudit = false;
};

core::EngineConfig engineConfig(const DataRunOptions& o, int threads) {
  core::EngineConfig config;
  config.contact.law = o.law == "hertz" ? core::NormalLaw::Hertz : core::NormalLaw::Hooke;
  config.contact.kn = o.kn;
  config.contact.kt = o.kt.value_or(2.0 / 7.0 * o.kn);
  config.contact.gammaN = o.gammaN;
  config.contact.gammaT = o.gammaT;
  config.contact.mu = o.mu;
  config.dt = o.dt;
  config.skin = o.skin;
  config.gravity = core::chuteGravity(o.theta);
  config.threads = threads;
  config.energyAudit = o.energyAudit;
  return config;
}

void printEnergy(const core::Engine& engine) {
  fmt::print("step {:>8}  ke_translational {:.10f}  ke_rotational {:.10f}\n", engine.stepCount(),
             engine.translationalKineticEnergy(), engine.rotationalKineticEnergy());
}

int runDataFile(const DataRunOptions& o, int threads) {
  io::LammpsData data = io::readLammpsData(o.data, o.fixedTypes);
  const core::EngineConfig config = engineConfig(o, threads);
  if (!o.output.empty() && fs::exists(o.output) && !o.force) {
    throw UsageError(fmt::format("{} exists: choose another -o or pass --force", o.output.string()));
  }
  core::Engine engine(std::move(data.particles), data.box, config);
  printEnergy(engine);
  run::ProgressBar progress("run-data", o.steps, run::ProgressUnit::Steps, static_cast<std::int64_t>(engine.particles().size()));
  engine.setup();
  const std::int64_t chunk = std::max<std::int64_t>(1, o.steps / 100);
  for (std::int64_t done = 0; done < o.steps;) {
    const std::int64_t n = std::min(chunk, o.steps - done);
    engine.run(n);
    done += n;
    progress.update(done, engine.time());
  }
  progress.finish(engine.time());
  const double wall = progress.elapsedSeconds();
  printEnergy(engine);
  fmt::print("wall {:.3f} s  {:.4e} atom-steps/s  threads {}  rebuilds {}  pairs {}  contacts {}\n", wall,
             static_cast<double>(o.steps) * static_cast<double>(engine.particles().size()) / wall, threads,
             engine.stats().rebuilds, engine.stats().pairs, engine.stats().contacts);
  if (o.energyAudit) {
    const core::EnergyLedger l = engine.energyLedger();
    fmt::print("energy (m g d): gravity {:.8g} = kinetic + elastic change {:.8g} + dashpots {:.8g} + tangential {:.8g} + "
               "residual {:.3e} ({:.2e} of the energy that flowed and is held)\n",
               l.gravity, l.kinetic + l.normalElastic - l.start, l.normalDamping, l.tangential, l.residual(),
               l.residual() / l.scale());
  }
  if (!o.output.empty()) {
    io::writeLammpsData(o.output, engine.particles(), engine.box(), data.zlo, data.zhi,
                        fmt::format("booming run-data {} after {} steps", o.data.string(), o.steps));
  }
  return 0;
}

}  // namespace

Command addRunData(CLI::App& cli) {
  auto o = std::make_shared<DataRunOptions>();
  auto* cmd = cli.add_subcommand("run-data", "Run a LAMMPS data file (atom_style sphere) as LAMMPS's chute benchmark does");
  cmd->add_option("file", o->data, "LAMMPS data file (plain or .gz)")->required();
  cmd->add_option("--steps", o->steps, "Number of time steps")->check(CLI::NonNegativeNumber);
  cmd->add_option("--kn", o->kn, "Normal stiffness, mg/d");
  cmd->add_option("--kt", o->kt, "Tangential stiffness, mg/d (default 2 kn / 7)");
  cmd->add_option("--gamma-n", o->gammaN, "Normal damping per unit effective mass, sqrt(g/d)");
  cmd->add_option("--gamma-t", o->gammaT, "Tangential damping per unit effective mass");
  cmd->add_option("--mu", o->mu, "Friction coefficient");
  cmd->add_option("--theta", o->theta, "Chute inclination, degrees");
  cmd->add_option("--dt", o->dt, "Time step, sqrt(d/g)");
  cmd->add_option("--skin", o->skin, "Neighbour skin, d");
  cmd->add_option("--fixed-type", o->fixedTypes, "Atom types that are fixed (the base)");
  cmd->add_option("--law", o->law, "Contact law")->check(CLI::IsMember({"hooke", "hertz"}));
  cmd->add_option("-o,--output", o->output, "Write the final state as a LAMMPS data file");
  cmd->add_flag("--force", o->force, "Replace an existing output file");
  cmd->add_flag("--energy-audit", o->energyAudit, "Keep the energy ledger and print the balance");
  return {cmd, [o](const Globals& g) { return runDataFile(*o, g.threads); }};
}

}  // namespace booming::app::commands

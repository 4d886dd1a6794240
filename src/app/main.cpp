// booming: command-line front end. Subcommands:
//   run       the embedded default scene: a short flowing chute, outputs under recordings/default/
//   run-data  a LAMMPS data file with LAMMPS-style parameters (the cross-code workload)

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include "app/progress.hpp"
#include "core/engine.hpp"
#include "core/packing.hpp"
#include "io/lammps_data.hpp"

namespace fs = std::filesystem;
using namespace booming;

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double mobileCount(const core::Particles& p) {
  double n = 0;
  for (auto f : p.fixed) n += f ? 0 : 1;
  return n;
}

double meanDownslopeVelocity(const core::Particles& p) {
  double sum = 0.0;
  double n = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i]) continue;
    sum += p.vx[i];
    n += 1.0;
  }
  return n > 0 ? sum / n : 0.0;
}

// Creates `dir` for a new result; refuses to reuse a folder that holds one unless `force`.
void prepareOutputFolder(const fs::path& dir, bool force) {
  if (fs::exists(dir / "summary.json") && !force) {
    throw UsageError(fmt::format("{} already holds a result (summary.json): choose another folder with -o, "
                                 "or pass --force to replace it",
                                 dir.string()));
  }
  fs::create_directories(dir);
}

void writeAtomically(const fs::path& path, const std::string& text) {
  const fs::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary);
    out << text;
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", temporary.string()));
  }
  fs::rename(temporary, path);
}

struct RunDefaults {
  double time = 20.0;
  double theta = 25.0;
  double kn = 2e4;
  double restitution = 0.88;
  double mu = 0.5;
  std::size_t grains = 2000;
  double stepsPerCollision = 50.0;
  double sampleInterval = 0.05;
  std::uint64_t seed = 1;
};

int runDefaultScene(const RunDefaults& o, const fs::path& outDir, int threads, bool force) {
  core::ChuteBedSpec spec;
  spec.mobile = o.grains;
  spec.seed = o.seed;
  core::Box box;
  core::Particles particles = core::makeChuteBed(spec, box);
  core::EngineConfig config;
  config.contact = core::paperContact(o.kn, o.restitution, o.mu);
  const core::TimeStepChoice step = core::chooseTimeStep(config.contact, 1.0, std::nullopt, o.stepsPerCollision);
  if (step.warning) fmt::print(stderr, "warning: {}\n", *step.warning);
  config.dt = step.dt;
  config.gravity = core::chuteGravity(o.theta);
  config.threads = threads;
  core::Engine engine(std::move(particles), box, config);
  const double mobile = mobileCount(engine.particles());
  prepareOutputFolder(outDir, force);  // only once every parameter is known to be valid

  const auto totalSteps = static_cast<std::int64_t>(std::ceil(o.time / config.dt));
  const auto sampleSteps = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::round(o.sampleInterval / config.dt)));
  std::string series = "# time[sqrt(d/g)] ke_translational[mgd/grain] ke_rotational[mgd/grain] vx_mean[sqrt(gd)]\n";
  app::ProgressBar progress("chute", totalSteps, static_cast<std::int64_t>(engine.particles().size()));
  engine.setup();
  for (std::int64_t done = 0; done < totalSteps;) {
    const std::int64_t chunk = std::min(sampleSteps, totalSteps - done);
    engine.run(chunk);
    done += chunk;
    series += fmt::format("{:.6f} {:.9e} {:.9e} {:.9e}\n", engine.time(),
                          engine.translationalKineticEnergy() / mobile, engine.rotationalKineticEnergy() / mobile,
                          meanDownslopeVelocity(engine.particles()));
    progress.update(done, engine.time());
  }
  progress.finish(engine.time());
  const double wall = progress.elapsedSeconds();

  writeAtomically(outDir / "series.txt", series);
  const auto& z = engine.particles().z;
  const double top = z.empty() ? 1.0 : *std::max_element(z.begin(), z.end()) + 1.0;
  io::writeLammpsData(outDir / "final.data", engine.particles(), engine.box(), 0.0, top,
                      "booming default chute, final state");
  const double grainSteps = static_cast<double>(totalSteps) * static_cast<double>(engine.particles().size());
  writeAtomically(outDir / "summary.json",
                  fmt::format("{{\n  \"scene\": \"default-chute\",\n  \"grains\": {},\n  \"mobile\": {},\n"
                              "  \"theta_deg\": {},\n  \"kn\": {},\n  \"e_n\": {},\n  \"gamma_n\": {},\n"
                              "  \"mu\": {},\n  \"dt\": {},\n  \"tc_over_dt\": {},\n  \"steps\": {},\n"
                              "  \"time\": {},\n  \"threads\": {},\n  \"wall_seconds\": {:.3f},\n"
                              "  \"grain_steps_per_second\": {:.4e},\n  \"rebuilds\": {}\n}}\n",
                              engine.particles().size(), mobile, o.theta, o.kn, o.restitution,
                              config.contact.gammaN, o.mu, config.dt, step.stepsPerCollision, totalSteps,
                              engine.time(), threads, wall, grainSteps / wall, engine.stats().rebuilds));
  fmt::print("wrote {}/series.txt, final.data, summary.json ({} grains, {} steps, {:.1f} s, {:.3e} grain-steps/s)\n",
             outDir.string(), engine.particles().size(), totalSteps, wall, grainSteps / wall);
  return 0;
}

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
  double skin = 0.1;
  std::vector<int> fixedTypes{2};
  std::string law = "hooke";
  fs::path output;
  bool force = false;
};

int runDataFile(const DataRunOptions& o, int threads) {
  io::LammpsData data = io::readLammpsData(o.data, o.fixedTypes);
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
  if (!o.output.empty() && fs::exists(o.output) && !o.force) {
    throw UsageError(fmt::format("{} exists: choose another -o or pass --force", o.output.string()));
  }
  core::Engine engine(std::move(data.particles), data.box, config);
  fmt::print("step {:>8}  ke_translational {:.10f}  ke_rotational {:.10f}\n", 0,
             engine.translationalKineticEnergy(), engine.rotationalKineticEnergy());
  app::ProgressBar progress("run-data", o.steps, static_cast<std::int64_t>(engine.particles().size()));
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
  fmt::print("step {:>8}  ke_translational {:.10f}  ke_rotational {:.10f}\n", engine.stepCount(),
             engine.translationalKineticEnergy(), engine.rotationalKineticEnergy());
  fmt::print("wall {:.3f} s  {:.4e} atom-steps/s  threads {}  rebuilds {}  pairs {}  contacts {}\n", wall,
             static_cast<double>(o.steps) * static_cast<double>(engine.particles().size()) / wall, threads,
             engine.stats().rebuilds, engine.stats().pairs, engine.stats().contacts);
  if (!o.output.empty()) {
    io::writeLammpsData(o.output, engine.particles(), engine.box(), data.zlo, data.zhi,
                        fmt::format("booming run-data {} after {} steps", o.data.string(), o.steps));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"booming: DEM explorer of granular chute flow and the sound of booming dunes"};
  cli.require_subcommand(1);
  int threads = 2;
  cli.add_option("--threads", threads, "Worker threads (results do not depend on it)")->check(CLI::Range(1, 256));

  RunDefaults run;
  fs::path runOut = "recordings/default";
  bool runForce = false;
  auto* runCmd = cli.add_subcommand("run", "Run the default scene: a short flowing chute (outputs in recordings/)");
  runCmd->add_option("--time", run.time, "Simulated time, sqrt(d/g)")->check(CLI::PositiveNumber);
  runCmd->add_option("--theta", run.theta, "Chute inclination, degrees")->check(CLI::Range(0.0, 90.0));
  runCmd->add_option("--kn", run.kn, "Normal stiffness kn, mg/d")->check(CLI::PositiveNumber);
  runCmd->add_option("--restitution", run.restitution, "Normal restitution e_n, in (0, 1]");
  runCmd->add_option("--mu", run.mu, "Friction coefficient");
  runCmd->add_option("--grains", run.grains, "Number of mobile grains")->check(CLI::Range(1, 10000000));
  runCmd->add_option("--tc-over-dt", run.stepsPerCollision, "Time steps per collision time t_c (>= 5; 50 default)");
  runCmd->add_option("--seed", run.seed, "Random seed");
  runCmd->add_option("-o,--output", runOut, "Output folder");
  runCmd->add_flag("--force", runForce, "Replace an existing result in the output folder");

  DataRunOptions data;
  auto* dataCmd = cli.add_subcommand("run-data", "Run a LAMMPS data file (atom_style sphere) as LAMMPS's chute benchmark does");
  dataCmd->add_option("file", data.data, "LAMMPS data file (plain or .gz)")->required();
  dataCmd->add_option("--steps", data.steps, "Number of time steps")->check(CLI::NonNegativeNumber);
  dataCmd->add_option("--kn", data.kn, "Normal stiffness, mg/d");
  dataCmd->add_option("--kt", data.kt, "Tangential stiffness, mg/d (default 2 kn / 7)");
  dataCmd->add_option("--gamma-n", data.gammaN, "Normal damping per unit effective mass, sqrt(g/d)");
  dataCmd->add_option("--gamma-t", data.gammaT, "Tangential damping per unit effective mass");
  dataCmd->add_option("--mu", data.mu, "Friction coefficient");
  dataCmd->add_option("--theta", data.theta, "Chute inclination, degrees");
  dataCmd->add_option("--dt", data.dt, "Time step, sqrt(d/g)");
  dataCmd->add_option("--skin", data.skin, "Neighbour skin, d");
  dataCmd->add_option("--fixed-type", data.fixedTypes, "Atom types that are fixed (the base)");
  dataCmd->add_option("--law", data.law, "Contact law")->check(CLI::IsMember({"hooke", "hertz"}));
  dataCmd->add_option("-o,--output", data.output, "Write the final state as a LAMMPS data file");
  dataCmd->add_flag("--force", data.force, "Replace an existing output file");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (runCmd->parsed()) return runDefaultScene(run, runOut, threads, runForce);
    if (dataCmd->parsed()) return runDataFile(data, threads);
  } catch (const core::ParameterError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const io::FormatError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}

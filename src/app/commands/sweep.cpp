// booming sweep: every point of a scene's [sweep] run and analysed, with fitted power laws (app/sweep_command.hpp).

#include <memory>

#include "app/commands/commands.hpp"
#include "app/sweep_command.hpp"

namespace booming::app::commands {

Command addSweep(CLI::App& cli) {
  auto o = std::make_shared<SweepOptions>();
  auto* cmd = cli.add_subcommand("sweep", "Run and analyse every point of a scene's [sweep]; one results table "
                                          "(sweep.csv, sweep.h5) with fitted power laws (fits.json, sweep.png). "
                                          "Reruns skip done points; mpirun -n K spreads them");
  cmd->add_option("scene", o->scene, "A scene with a [sweep] (shipped name or TOML file)")->required();
  cmd->add_option("--set", o->overrides, "Override a key (repeatable)");
  cmd->add_option("-o,--output", o->output, "Output folder (default recordings/<scene.name>/)");
  cmd->add_flag("--force", o->force, "Rerun the points already done");
  cmd->add_option("--from", o->window.from, "Analyse each run from this time on, sqrt(d/g)");
  cmd->add_option("--after-stop", o->window.afterStop, "Analyse each run from this long after its flow stopped");
  cmd->add_option("--length", o->window.length, "Length of each analysed window, sqrt(d/g)");
  cmd->add_option("--jobs", o->jobs, "Runs at once, each in its own process with one engine thread")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  return {cmd, [o](const Globals& g) {
            g.applyAccuracy(o->overrides);
            return sweepCommand(*o);
          }};
}

}  // namespace booming::app::commands

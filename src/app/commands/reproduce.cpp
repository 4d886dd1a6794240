// booming reproduce: the study of the paper's claims (src/study/, app/reproduce_command.hpp), or its quick plan.

#include <memory>

#include "app/commands/commands.hpp"
#include "app/reproduce_command.hpp"

namespace booming::app::commands {

Command addReproduce(CLI::App& cli) {
  auto o = std::make_shared<ReproduceOptions>();
  auto* cmd = cli.add_subcommand("reproduce", "The paper's study beside its statements: "
                                              "recordings/reproduce/report.md with plots (resumable)");
  cmd->add_flag("--quick", o->quick,
                "From the shipped steady states, 3 stiffnesses, 3 depths, 40 sqrt(d/g) records (about 15 minutes)");
  cmd->add_flag("--smoke", o->smoke,
                "The study's machinery on beds of a few hundred grains in about a minute (a check, not the paper)");
  cmd->add_option("-o,--output", o->output, "Output folder")->capture_default_str();
  cmd->add_flag("--force", o->force, "Rerun the points already done");
  cmd->add_option("--jobs", o->jobs,
                  "Points at once, each in its own process with one engine thread (1: one at a time, with --threads)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  cmd->add_option("--diameter", o->diameter, "Grain diameter d for the Hz, m")->capture_default_str();
  cmd->add_flag("--dry-run", o->dryRun, "Print what the study has done and runs next; run nothing");
  cmd->add_flag("--report-only", o->reportOnly,
                "Write the study's report and figures from what it has done so far; run nothing");
  return {cmd, [o](const Globals& g) {
            if (g.threadsGiven) o->threads = g.threads;
            return reproduceCommand(*o);
          }};
}

}  // namespace booming::app::commands

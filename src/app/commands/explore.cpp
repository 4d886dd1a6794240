// booming explore: the interactive explorer (ui/explore/, app/explore_command.hpp): a window, a browser, or a scripted demo.

#include <memory>

#include "app/commands/commands.hpp"
#include "app/explore_command.hpp"

namespace booming::app::commands {

Command addExplore(CLI::App& cli) {
  auto o = std::make_shared<ExploreOptions>();
  auto* cmd = cli.add_subcommand(
      "explore", "The interactive explorer: the bed, its spectrum and controls, live (a window, a browser with --serve, "
                 "or a scripted demo video with --script)");
  cmd->add_option("scene", o->source, "Scene (shipped name or TOML file)")->capture_default_str();
  cmd->add_option("--set", o->overrides, "Override a scene key (repeatable)");
  cmd->add_option("--size", o->size, "WIDTHxHEIGHT of the frame (even)")->capture_default_str();
  cmd->add_option("--diameter", o->diameter, "Grain diameter d for Hz and the sound, m")
      ->capture_default_str()
      ->check(CLI::Range(1e-7, 1.0));
  cmd->add_option("--serve", o->serve,
                  "Serve the frames to a browser on this port (0: any free port), input back from the page");
  cmd->add_option("--bind", o->bind, "Address to serve on (default localhost only)")->capture_default_str();
  cmd->add_flag("--window", o->window, "A window as well as --serve");
  cmd->add_flag("--headless", o->headless, "No window (with --serve)");
  cmd->add_option("--script", o->script,
                  "A demo script (TOML: timed actions): runs headless, in lockstep, into a video with sound")
      ->check(CLI::ExistingFile);
  cmd->add_option("--state-file", o->stateFile, "Rewrite the explorer's state (JSON) here 4 times a second");
  cmd->add_option("-o,--output", o->output, "Folder for records, screenshots, sounds and the prepared bed")
      ->capture_default_str();
  cmd->add_option("--quit-after", o->quitAfter, "Quit after this many wall seconds (0: when closed)");
  cmd->add_flag("--force", o->force, "A script may replace its video");
  return {cmd, [o](const Globals& g) {
            g.applyAccuracy(o->overrides);
            if (g.threadsGiven) o->threads = g.threads;
            return exploreCommand(*o);
          }};
}

}  // namespace booming::app::commands

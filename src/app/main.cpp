// booming: the command line. Each subcommand lives in its own file under app/commands/ (run, scene, analyse,
// render, explore, sweep, reproduce, hertz, sonify, export, run-data; `booming --help` lists them); this file
// lists them, dispatches to the one given, and turns what fails into an exit code.

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "app/commands/commands.hpp"
#ifdef BOOMING_WITH_RENDER
#include "app/explore_command.hpp"
#include "render/gl_context.hpp"
#include "render/video_encoder.hpp"
#endif
#include "core/contact_model.hpp"
#include "io/errors.hpp"
#include "run/runner.hpp"
#include "run/stop_request.hpp"
#include "scene/scene.hpp"
#include "sound/sonify.hpp"

namespace fs = std::filesystem;
using namespace booming;

namespace {

// The exit codes (README.md): 2 bad input (a scene, a file, an option, a parameter, a damaged file of ours),
// 3 the watchdog stopped the run, 4 the operating system refused (no space, no permission, a read-only
// folder, a path that vanished); anything else that fails, 1.
int exitCodeFor(const std::exception& e) {
  if (dynamic_cast<const run::WatchdogError*>(&e)) return 3;  // the run stopped itself: cause and fix named
  if (dynamic_cast<const io::SystemError*>(&e) || dynamic_cast<const fs::filesystem_error*>(&e)) return 4;
#ifdef BOOMING_WITH_RENDER
  if (const auto* video = dynamic_cast<const render::EncodeError*>(&e); video && video->systemError != 0) return 4;
#endif
  const bool badInput = dynamic_cast<const core::ParameterError*>(&e) || dynamic_cast<const io::FormatError*>(&e) ||
                        dynamic_cast<const scene::SceneError*>(&e) || dynamic_cast<const sound::SoundError*>(&e) ||
                        dynamic_cast<const app::commands::UsageError*>(&e) || dynamic_cast<const std::invalid_argument*>(&e)
#ifdef BOOMING_WITH_RENDER
                        || dynamic_cast<const render::RenderError*>(&e) || dynamic_cast<const app::ExploreError*>(&e)
#endif
      ;
  return badInput ? 2 : 1;
}

// "cannot create directories PATH: the system's reason and what to do" from the standard library's
// "filesystem error: cannot create directories: Read-only file system [PATH]".
std::string describe(const fs::filesystem_error& e) {
  std::string operation = e.what();
  const std::string prefix = "filesystem error: ";
  if (operation.rfind(prefix, 0) == 0) operation = operation.substr(prefix.size());
  const std::size_t reason = operation.find(": " + e.code().message());
  if (reason != std::string::npos) operation = operation.substr(0, reason);
  const std::string paths = e.path1().string() + (e.path2().empty() ? "" : " to " + e.path2().string());
  return fmt::format("{} {}: {}", operation, paths, io::systemReason(e.code().value(), e.path1()));
}

}  // namespace

int main(int argc, char** argv) {
  namespace commands = app::commands;
  CLI::App cli{"booming: DEM explorer of granular chute flow and the sound of booming dunes"};
  cli.require_subcommand(1);
  commands::Globals globals;
  auto* threadsOption =
      cli.add_option("--threads", globals.threads, "Worker threads (results do not depend on it)")->check(CLI::Range(1, 256));
  cli.add_option("--accuracy", globals.accuracy,
                 "A measured speed/accuracy preset for a scene: draft (t_c/dt 20, about 2.5x faster), default (50), "
                 "reference (200); docs/accuracy.md")
      ->check(CLI::IsMember({"draft", "default", "reference"}));
  const std::vector<commands::Command> subcommands = {
      commands::addRun(cli),       commands::addScene(cli),     commands::addAnalyse(cli),
#ifdef BOOMING_WITH_RENDER
      commands::addRender(cli),    commands::addExplore(cli),
#endif
      commands::addSweep(cli),     commands::addReproduce(cli), commands::addHertz(cli),
      commands::addSonify(cli),    commands::addExport(cli),    commands::addRunData(cli),
  };
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  globals.threadsGiven = threadsOption->count() > 0;
  try {
    for (const auto& command : subcommands) {
      if (command.app->parsed()) return command.run(globals);
    }
  } catch (const run::Stopped& e) {
    fmt::print(stderr, "\n{}\n", e.what());
    return run::stopExitCode(e.signal);
  } catch (const fs::filesystem_error& e) {
    fmt::print(stderr, "error: {}\n", describe(e));
    return exitCodeFor(e);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    const int code = exitCodeFor(e);
    if (code == 4) {
      // A write the system refused (a full disk) can leave HDF5 holding a file it failed to close; its exit
      // handler would try that file's writes again, and has crashed doing so. Every file of ours is closed
      // or abandoned by now: leave without it.
      std::fflush(nullptr);
      std::_Exit(code);
    }
    return code;
  }
  return 0;
}

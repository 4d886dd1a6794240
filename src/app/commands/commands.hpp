#pragma once
// The subcommands of `booming`, one file each in this folder: each adds itself to the command line (its
// options, their help and checks) and returns what runs it once the line is parsed: it calls the libraries
// and prints. main.cpp only lists them, dispatches, and turns exceptions into exit codes.

#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace booming::app::commands {

// The options of `booming` itself, which every subcommand may read.
struct Globals {
  int threads = 2;            // --threads
  bool threadsGiven = false;  // whether --threads was given (else each command keeps its own default)
  std::string accuracy;       // --accuracy PRESET (empty: none)
  // --accuracy as the first --set of a command that takes a scene: integration.accuracy=PRESET.
  void applyAccuracy(std::vector<std::string>& overrides) const {
    if (!accuracy.empty()) overrides.insert(overrides.begin(), "integration.accuracy=" + accuracy);
  }
};

// A subcommand once added: its CLI11 app (parsed() when it was chosen) and its action (the exit code).
struct Command {
  CLI::App* app = nullptr;
  std::function<int(const Globals&)> run;
};

// Bad input that CLI11 cannot see (a folder that already holds a result, nothing to resume): exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A shipped scene's name or a TOML file, with its --set overrides applied and the result checked.
scene::Scene resolveScene(const std::string& nameOrPath, const std::vector<std::string>& overrides);

Command addRun(CLI::App& cli);
Command addScene(CLI::App& cli);
Command addAnalyse(CLI::App& cli);
Command addSonify(CLI::App& cli);
Command addHertz(CLI::App& cli);
Command addSweep(CLI::App& cli);
Command addReproduce(CLI::App& cli);
Command addExport(CLI::App& cli);
Command addRunData(CLI::App& cli);
#ifdef BOOMING_WITH_RENDER
Command addRender(CLI::App& cli);
Command addExplore(CLI::App& cli);
#endif

}  // namespace booming::app::commands

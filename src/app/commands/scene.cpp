// booming scene: a scene (or the defaults) printed as complete TOML, or the list of the shipped ones.

#include <fmt/core.h>

#include <memory>

#include "app/commands/commands.hpp"

namespace booming::app::commands {

scene::Scene resolveScene(const std::string& nameOrPath, const std::vector<std::string>& overrides) {
  scene::Scene s = scene::loadScene(scene::resolveScenePath(nameOrPath));
  for (const auto& o : overrides) scene::applyOverride(s, o);
  scene::validate(s, "the scene after --set");
  return s;
}

namespace {

struct SceneOptions {
  std::string name = "teaching-demo";
  std::vector<std::string> overrides;
  bool defaults = false;
  bool list = false;
};

int printScene(const SceneOptions& o) {
  if (o.list) {
    for (const auto& n : scene::shippedScenes()) fmt::print("{}\n", n);
    return 0;
  }
  scene::Scene s;
  if (!o.defaults) {
    s = resolveScene(o.name, o.overrides);
  } else {
    for (const auto& a : o.overrides) scene::applyOverride(s, a);
  }
  fmt::print("{}", scene::toToml(s));
  return 0;
}

}  // namespace

Command addScene(CLI::App& cli) {
  auto o = std::make_shared<SceneOptions>();
  auto* cmd = cli.add_subcommand("scene", "Print a scene as complete TOML (every key, with units)");
  cmd->add_option("scene", o->name, "A shipped scene's name or a TOML file")->capture_default_str();
  cmd->add_flag("--defaults", o->defaults, "Print the complete default scene (the paper's values)");
  cmd->add_flag("--list", o->list, "List the shipped scenes");
  cmd->add_option("--set", o->overrides, "Override a key (repeatable)");
  return {cmd, [o](const Globals& g) {
            g.applyAccuracy(o->overrides);
            return printScene(*o);
          }};
}

}  // namespace booming::app::commands

// booming export: a run's state as a LAMMPS dump, extended XYZ or LAMMPS data file (for OVITO or LAMMPS).

#include <fmt/core.h>

#include <filesystem>
#include <memory>

#include "app/commands/commands.hpp"
#include "io/export.hpp"
#include "io/h5md.hpp"
#include "io/lammps_data.hpp"

namespace booming::app::commands {

namespace fs = std::filesystem;

namespace {

struct ExportOptions {
  fs::path dir;
  std::string format;
  fs::path output;
  bool force = false;
};

int exportState(const ExportOptions& o) {
  const fs::path statePath = fs::is_directory(o.dir) ? o.dir / "state.h5" : o.dir;
  io::SavedState state = io::readState(statePath);
  const std::string extension = o.format == "extxyz" ? ".extxyz" : o.format == "lammps-data" ? ".data" : ".dump";
  const fs::path out = o.output.empty() ? statePath.parent_path() / ("state" + extension) : o.output;
  if (fs::exists(out) && !o.force) {
    throw UsageError(fmt::format("{} exists: choose another -o or pass --force", out.string()));
  }
  const auto [zlo, zhi] = io::openZExtent(state.particles);
  if (o.format == "lammps-dump") {
    io::writeLammpsDump(out, state.particles, state.box, state.step, zlo, zhi);
  } else if (o.format == "extxyz") {
    io::writeExtxyz(out, state.particles, state.box, state.time, zlo, zhi);
  } else {
    io::writeLammpsData(out, state.particles, state.box, zlo, zhi,
                        fmt::format("booming state {} at step {}", statePath.string(), state.step));
  }
  fmt::print("wrote {} ({} grains, step {})\n", out.string(), state.particles.size(), state.step);
  return 0;
}

}  // namespace

Command addExport(CLI::App& cli) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = cli.add_subcommand("export", "Export a run's state.h5 for OVITO or LAMMPS");
  cmd->add_option("dir", o->dir, "A run folder (or a state.h5 file)")->required();
  cmd->add_option("--format", o->format, "lammps-dump | extxyz | lammps-data")
      ->required()
      ->check(CLI::IsMember({"lammps-dump", "extxyz", "lammps-data"}));
  cmd->add_option("-o,--output", o->output, "Output file (default DIR/state.dump|.extxyz|.data)");
  cmd->add_flag("--force", o->force, "Replace an existing output file");
  return {cmd, [o](const Globals&) { return exportState(*o); }};
}

}  // namespace booming::app::commands

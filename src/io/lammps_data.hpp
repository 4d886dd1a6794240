#pragma once
// LAMMPS data files (atom_style sphere: `Atoms` id type diameter density x y z [ix iy iz], `Velocities` id
// vx vy vz wx wy wz), read with LF or CR LF line ends, plain or gzip-compressed, and written back; and
// LAMMPS `dump custom` snapshots (for comparisons with LAMMPS runs).

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "io/errors.hpp"

namespace booming::io {

struct LammpsData {
  core::Particles particles;  // in file order
  core::Box box;
  double xlo = 0.0, ylo = 0.0, zlo = 0.0, zhi = 0.0;  // box origin and z extent as written
  std::vector<int> fixedTypes;                          // types marked fixed at reading
};

// Reads a data file. Grains whose type is in `fixedTypes` are fixed. Positions are shifted so that the
// box starts at (0, 0); image flags are ignored (positions are wrapped). Throws FormatError.
LammpsData readLammpsData(const std::filesystem::path& path, const std::vector<int>& fixedTypes = {});

// Writes a data file that LAMMPS reads with `atom_style sphere` (positions relative to the box origin,
// density = mass / (pi d^3 / 6)). Written to a temporary name and renamed, so a failure leaves no half file.
void writeLammpsData(const std::filesystem::path& path, const core::Particles& particles, const core::Box& box,
                     double zlo, double zhi, const std::string& title);

struct DumpFrame {
  std::int64_t step = 0;
  std::vector<std::string> columns;         // e.g. id type x y z vx vy vz omegax omegay omegaz
  std::vector<std::vector<double>> values;  // values[row][column]
  int column(const std::string& name) const;  // -1 when absent
};

// Reads the first snapshot of a `dump custom` file (plain or gzip). Throws FormatError.
DumpFrame readLammpsDump(const std::filesystem::path& path);

}  // namespace booming::io

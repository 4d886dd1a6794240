#pragma once
// Exports of a state for OVITO and LAMMPS users (OVITO does not read H5MD): a LAMMPS `dump custom`
// snapshot (LAMMPS `rerun` and `read_dump` read it) and extended XYZ. Grains are written in id order; the
// open z extent is written as [zlo, zhi]. Each file is written under a temporary name and renamed.

#include <cstdint>
#include <filesystem>

#include "core/engine.hpp"

namespace booming::io {

void writeLammpsDump(const std::filesystem::path& path, const core::Particles& particles, const core::Box& box,
                     std::int64_t step, double zlo, double zhi);

void writeExtxyz(const std::filesystem::path& path, const core::Particles& particles, const core::Box& box,
                 double time, double zlo, double zhi);

// The z extent to write for an open-z box: [min(0, lowest bottom), highest top + 1] (d).
std::pair<double, double> openZExtent(const core::Particles& particles);

}  // namespace booming::io

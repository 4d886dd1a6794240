#pragma once
// Structure-of-arrays storage of the grains. Units: d, sqrt(d/g), m (see units.hpp).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/column.hpp"

namespace booming::core {

// Moment of inertia of a solid sphere: I = kInertiaFactor m r^2 (= m d^2 / 10).
inline constexpr double kInertiaFactor = 0.4;

struct Particles {
  std::vector<std::int64_t> id;    // stable identifier (LAMMPS atom id), unchanged by sorting
  std::vector<std::uint8_t> type;  // LAMMPS atom type (1 mobile, 2 base in data.chute); informational
  std::vector<std::uint8_t> fixed; // 1: never moves, gets no force integration (the rough base)
  Column<double> x, y, z;     // position, d
  Column<double> vx, vy, vz;  // velocity, sqrt(gd)
  Column<double> wx, wy, wz;  // angular velocity, sqrt(g/d)
  Column<double> fx, fy, fz;  // force, mg (contacts plus gravity)
  Column<double> tx, ty, tz;  // torque, mgd
  Column<double> radius;      // d
  Column<double> mass;        // m

  std::size_t size() const { return x.size(); }

  // Appends a grain at rest.
  void add(std::int64_t grainId, double px, double py, double pz, double grainRadius, double grainMass,
           bool isFixed, std::uint8_t grainType = 1);

  void reserve(std::size_t n);
  void clear();

  // Applies new[k] = old[order[k]] to every array, on `threads` threads.
  void permute(const std::vector<std::uint32_t>& order, Column<double>& scratch, int threads = 1);
};

}  // namespace booming::core

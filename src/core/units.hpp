#pragma once

#include <numbers>
// Unit system of the whole engine (dimensionless, as in the paper):
//   length  d          (nominal grain diameter)
//   time    sqrt(d/g)
//   mass    m          (mass of a grain of diameter d; density 6/pi)
//   force   m g,  stiffness m g / d,  energy m g d,  damping rate sqrt(g/d)
// Every quantity in the public headers is expressed in these units unless its comment says otherwise.

namespace booming::core {

inline constexpr double kPi = std::numbers::pi;

// Density that gives a grain of diameter 1 the mass 1.
inline constexpr double kUnitDensity = 6.0 / kPi;

// Mass of a sphere of diameter `diameter` (d) and density `density` (m / d^3).
inline constexpr double sphereMass(double diameter, double density) {
  return density * kPi / 6.0 * diameter * diameter * diameter;
}

}  // namespace booming::core

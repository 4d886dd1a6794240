#pragma once
// Colour maps for grain values: a diverging map for signed values (blue down, white at rest, red up) and
// a sequential one for magnitudes; fixed grains in a neutral gray.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace booming::render {

using Rgba = std::array<std::uint8_t, 4>;

inline constexpr Rgba kFixedGray{128, 128, 128, 255};

// value / range clamped to [-1, 1]: -1 blue (33, 102, 172), 0 white, +1 red (178, 24, 43).
Rgba diverging(double value, double range);
// value / range clamped to [0, 1] through a perceptually ordered dark-blue -> teal -> yellow ramp.
Rgba sequential(double value, double range);

// ModeFilter: vz band-passed around the bed's mode frequency (by the caller), so the mode stands out.
enum class ColourMode { VerticalVelocity, Speed, DownslopeVelocity, Height, MobileFixed, ModeFilter };
ColourMode parseColourMode(const std::string& name);  // vz | speed | vx | height | mobile | mode
bool isSigned(ColourMode mode);

// A symmetric (signed) or upper (unsigned) range from the `percentile` of |values| (robust to a few fast
// grains); never zero.
double robustRange(std::vector<double> magnitudes, double percentile = 0.98);

}  // namespace booming::render

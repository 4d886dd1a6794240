#include "colormap.hpp"

#include <algorithm>
#include <cmath>

#include "gl_context.hpp"

namespace booming::render {

namespace {

std::uint8_t channel(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0))); }

Rgba mix(const std::array<double, 3>& a, const std::array<double, 3>& b, double t) {
  return {channel(a[0] + (b[0] - a[0]) * t), channel(a[1] + (b[1] - a[1]) * t), channel(a[2] + (b[2] - a[2]) * t),
          255};
}

}  // namespace

Rgba diverging(double value, double range) {
  const double t = range > 0.0 ? std::clamp(value / range, -1.0, 1.0) : 0.0;
  constexpr std::array<double, 3> white{247, 247, 247}, blue{33, 102, 172}, red{178, 24, 43};
  return t < 0.0 ? mix(white, blue, -t) : mix(white, red, t);
}

Rgba sequential(double value, double range) {
  const double t = range > 0.0 ? std::clamp(value / range, 0.0, 1.0) : 0.0;
  constexpr std::array<std::array<double, 3>, 4> stops{{{40, 30, 110}, {33, 120, 150}, {80, 190, 110}, {250, 230, 40}}};
  const double x = t * 3.0;
  const int k = std::min(2, static_cast<int>(x));
  return mix(stops[k], stops[k + 1], x - k);
}

ColourMode parseColourMode(const std::string& name) {
  if (name == "vz") return ColourMode::VerticalVelocity;
  if (name == "speed") return ColourMode::Speed;
  if (name == "vx") return ColourMode::DownslopeVelocity;
  if (name == "height") return ColourMode::Height;
  if (name == "mobile") return ColourMode::MobileFixed;
  if (name == "mode") return ColourMode::ModeFilter;
  throw RenderError("unknown colour mode '" + name + "': choose vz, speed, vx, height, mobile or mode (vz band-passed "
                    "around the bed's mode)");
}

bool isSigned(ColourMode mode) {
  return mode == ColourMode::VerticalVelocity || mode == ColourMode::DownslopeVelocity ||
         mode == ColourMode::ModeFilter;
}

double robustRange(std::vector<double> magnitudes, double percentile) {
  if (magnitudes.empty()) return 1.0;
  const auto k = static_cast<std::size_t>(std::clamp(percentile, 0.0, 1.0) * static_cast<double>(magnitudes.size() - 1));
  std::nth_element(magnitudes.begin(), magnitudes.begin() + static_cast<std::ptrdiff_t>(k), magnitudes.end());
  const double r = std::abs(magnitudes[k]);
  return r > 0.0 ? r : 1.0;
}

}  // namespace booming::render

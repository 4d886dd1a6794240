#pragma once
// The plots' layout rules, as plain functions of numbers and measured text widths (no drawing, so they are
// unit-tested): tick values and their labels for people ("0.02", "1500", "2k", "1 kHz"; never "1e+03" on a
// linear axis), as many ticks as fit without their labels touching; titles wrapped to the width; the corner
// of a data area where a legend covers the fewest drawn points.

#include <functional>
#include <string>
#include <vector>

namespace booming::ui {

// Measures a label's width in pixels (ImGui::CalcTextSize in the plots; a fixed advance in the tests).
using TextWidth = std::function<float(const std::string&)>;

struct Tick {
  double value = 0.0;
  std::string label;
};

// A number on an axis whose ticks are `step` apart: as many decimals as the step needs, thousands as "1500"
// below 10^4 and with SI prefixes (k, M, G) above, small ones with m, u (micro) below 10^-3; `unit` is
// appended after a space with the prefix ("1 kHz"). Zero is "0".
std::string formatTick(double value, double step, const std::string& unit = "");
// A log axis' decade label: 0.001 .. 1000 written out, else 1e-5, 1e6.
std::string formatDecade(double value);

// Ticks of a linear axis [min, max] at 1, 2, 5 x 10^k, the most of them (at most `most`) whose labels,
// `pixels` long axis, keep at least `gap` pixels between neighbours (horizontal: by width; vertical: by
// `lineHeight`). Log axes: decades (every second, third... when they crowd).
std::vector<Tick> layoutTicks(double min, double max, bool log, float pixels, bool horizontal, float lineHeight,
                              const TextWidth& width, float gap = 8.0f, int most = 8, const std::string& unit = "");

// `text` broken at spaces into lines no wider than `maxWidth` (a word longer than that stands alone).
std::vector<std::string> wrapText(const std::string& text, float maxWidth, const TextWidth& width);

// Which corner of the data area [x0, x1] x [y0, y1] a legend box of w x h covers fewest of `points`
// (x, y pairs in pixels): 0 top right, 1 top left, 2 bottom right, 3 bottom left (ties in that order).
int leastCoveredCorner(float x0, float y0, float x1, float y1, float w, float h, const std::vector<float>& points);

}  // namespace booming::ui

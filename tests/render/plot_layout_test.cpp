// The plots' layout rules on awkward axes (tiny, negative, wide, log, a second unit in Hz): ticks whose
// labels never touch at the axis' length, read like numbers people write (no "1e+03" on a linear axis), and
// say the value they stand at; titles wrapped to the width; legends put where they hide the fewest points.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ui/plot_layout.hpp"

namespace booming::ui {
namespace {

// A monospace font of 7 pixels per character, 13 high.
const TextWidth kWidth = [](const std::string& s) { return 7.0f * static_cast<float>(s.size()); };

// The value a label says (with its SI prefix), for checking that it stands at its tick.
double valueOf(std::string label) {
  const auto space = label.find(' ');
  if (space != std::string::npos) label = label.substr(0, space) + label.substr(space + 1, label.size() > space + 2 ? 1 : 0);
  double scale = 1.0;
  const char last = label.back();
  if (last == 'k') scale = 1e3;
  if (last == 'M') scale = 1e6;
  if (last == 'G') scale = 1e9;
  if (last == 'm') scale = 1e-3;
  if (last == 'u') scale = 1e-6;
  if (last == 'n') scale = 1e-9;
  if (scale != 1.0) label.pop_back();
  return std::stod(label) * scale;
}

void expectReadable(const std::vector<Tick>& ticks, double min, double max, float pixels, bool log) {
  ASSERT_GE(ticks.size(), 2u) << "too few ticks on [" << min << ", " << max << "]";
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const Tick& t = ticks[k];
    if (!log) {
      EXPECT_EQ(t.label.find("e+"), std::string::npos) << t.label;
      EXPECT_EQ(t.label.find("e-"), std::string::npos) << t.label;
    }
    const double step = ticks.size() > 1 ? std::abs(ticks[1].value - ticks[0].value) : 1.0;
    EXPECT_NEAR(valueOf(t.label), t.value, log ? 1e-9 * t.value : 0.01 * step) << t.label;
    if (k > 0) {
      const auto at = [&](double v) {
        return log ? (std::log10(v) - std::log10(min)) / (std::log10(max) - std::log10(min)) * pixels : (v - min) / (max - min) * pixels;
      };
      const double gap = at(t.value) - at(ticks[k - 1].value) - 0.5 * (kWidth(t.label) + kWidth(ticks[k - 1].label));
      EXPECT_GT(gap, 0.0) << ticks[k - 1].label << " touches " << t.label;
    }
  }
}

TEST(PlotLayout, LinearAxesOfEveryKindGetReadableTicksThatNeverTouch) {
  struct Case {
    double min, max;
    float pixels;
  } cases[] = {{0.0, 1e-5, 200.0f},    {-0.06, 0.06, 160.0f}, {-0.00, 0.06, 90.0f}, {0.0, 1e6, 300.0f},
               {0.55, 0.61, 120.0f},   {-3.0e4, 2.0e4, 250.0f}, {0.0, 25.0, 600.0f}, {13.0, 13.4, 400.0f}};
  for (const Case& c : cases) {
    const auto ticks = layoutTicks(c.min, c.max, false, c.pixels, true, 13.0f, kWidth);
    expectReadable(ticks, c.min, c.max, c.pixels, false);
  }
}

TEST(PlotLayout, TheProfilesVxAxisNoLongerRunsTogether) {
  // profiles.png's vx axis, 150 pixels: was "-00.010.020.030.040.050.06".
  const auto ticks = layoutTicks(-0.005, 0.065, false, 150.0f, true, 13.0f, kWidth);
  expectReadable(ticks, -0.005, 0.065, 150.0f, false);
  EXPECT_LE(ticks.size(), 4u);
}

TEST(PlotLayout, LogAxesThinTheirDecadesWhenTheyCrowd) {
  const auto wide = layoutTicks(1e-6, 1e2, true, 120.0f, true, 13.0f, kWidth);
  expectReadable(wide, 1e-6, 1e2, 120.0f, true);
  EXPECT_LT(wide.size(), 9u);
  const auto tall = layoutTicks(1e-6, 1.0, true, 300.0f, false, 13.0f, kWidth);
  EXPECT_EQ(tall.size(), 7u);
  EXPECT_EQ(tall.front().label, "1e-6");
  EXPECT_EQ(tall.back().label, "1");
  EXPECT_EQ(formatDecade(1e-3), "0.001");
  EXPECT_EQ(formatDecade(1e3), "1000");
}

TEST(PlotLayout, HertzReadAsPeopleWriteThem) {
  EXPECT_EQ(formatTick(1000.0, 1000.0, "Hz"), "1 kHz");
  EXPECT_EQ(formatTick(1500.0, 500.0, "Hz"), "1.5 kHz");
  EXPECT_EQ(formatTick(0.0, 500.0, "Hz"), "0 Hz");
  EXPECT_EQ(formatTick(200.0, 100.0, "Hz"), "200 Hz");
  EXPECT_EQ(formatTick(2000.0, 1000.0), "2000");
  EXPECT_EQ(formatTick(20000.0, 10000.0), "20k");
  EXPECT_EQ(formatTick(-0.02, 0.01), "-0.02");
  EXPECT_EQ(formatTick(2.5e-6, 5e-7), "2.5u");
  const auto ticks = layoutTicks(0.0, 5000.0, false, 320.0f, true, 13.0f, kWidth, 13.0f, 7, "Hz");
  for (const auto& t : ticks) EXPECT_EQ(t.label.find("e+"), std::string::npos) << t.label;
  expectReadable(ticks, 0.0, 5000.0, 320.0f, false);
}

TEST(PlotLayout, TitlesWrapToTheWidth) {
  const std::string title = "mode shape: each layer's vz against the top layer's at the peak, and the quarter wave";
  const auto lines = wrapText(title, 280.0f, kWidth);
  ASSERT_GE(lines.size(), 2u);
  std::string joined;
  for (const auto& l : lines) {
    EXPECT_LE(kWidth(l), 280.0f) << l;
    joined += (joined.empty() ? "" : " ") + l;
  }
  EXPECT_EQ(joined, title);
}

TEST(PlotLayout, LegendGoesWhereItHidesTheFewestPoints) {
  // Points crowd the top right and the bottom left: the legend goes top left (the first free corner).
  std::vector<float> points;
  for (int k = 0; k < 20; ++k) {
    points.insert(points.end(), {390.0f - k, 15.0f + k});
    points.insert(points.end(), {15.0f + k, 290.0f - k});
  }
  EXPECT_EQ(leastCoveredCorner(0, 0, 400, 300, 100, 40, points), 1);
  EXPECT_EQ(leastCoveredCorner(0, 0, 400, 300, 100, 40, {}), 0);
}

}  // namespace
}  // namespace booming::ui

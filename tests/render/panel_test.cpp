// The spectrum panel, drawn by Dear ImGui into an OSMesa frame: for a synthetic tone at 5 sqrt(g/d) the
// spectrum's peak is found there and its marker (red) is drawn at the pixel column of 5 on the axis; the
// chain model's marker (green) at its own frequency; the Hz axis (amber) is drawn; a PNG figure holds its
// curve where its axes put it.

#include <numbers>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "analysis/spectrum.hpp"
#include "render/gl_context.hpp"
#include "ui/imgui_gl.hpp"
#include "render/video_encoder.hpp"
#include "ui/figure.hpp"
#include "ui/plot.hpp"
#include "ui/spectrum_panel.hpp"

namespace booming::ui {
namespace {

TEST(SpectrumPanel, PeakMarkerSitsAtTheTonesFrequency) {
  constexpr int kW = 480;
  constexpr int kH = 480;
  render::OffscreenContext context(kW, kH);
  ImGuiLayer layer(kW, kH, 13.0f);
  const double dt = 0.0025;
  std::vector<double> x(8192);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(2.0 * std::numbers::pi * 5.0 * dt * static_cast<double>(i));
  const analysis::Spectrum s = analysis::welch(x, dt, 1024);
  SpectrumPanelData d;
  d.frequency = s.frequency;
  d.powerVz = s.power;
  d.powerKe = s.power;
  d.peakVz = analysis::findPeak(s, 1.0, 20.0).frequency;
  d.peakKe = d.peakVz;
  EXPECT_NEAR(d.peakVz, 5.0, s.resolution);
  d.chain = 8.0;
  d.maxFrequency = 20.0;
  d.hertzPerUnit = 221.0;
  d.overlay = {"synthetic tone at 5 sqrt(g/d)"};
  // The same layout as the panel: find where its first plot puts f = peak, by drawing a plot of the same
  // geometry ourselves (Plot is the panel's own component).
  float peakColumn = -1.0f, chainColumn = -1.0f;
  layer.frame([&] {
    drawSpectrumPanel(ImVec2(0, 0), ImVec2(kW, kH), d);
    const float font = ImGui::GetFontSize();
    const float top = 0.5f * font + 1.15f * font * static_cast<float>(d.overlay.size()) + 0.4f * font;
    const float height = 0.5f * (kH - top) - 0.2f * font;
    // An invisible probe with the panel's geometry (drawn under the panel, on the background list).
    Plot probe(ImGui::GetBackgroundDrawList(), ImVec2(0, top), ImVec2(kW, height), Axis{0.0, d.maxFrequency, false, ""},
               Axis{1e-6, 1.0, true, ""}, "");
    peakColumn = probe.toScreen(d.peakVz, 1.0).x;
    chainColumn = probe.toScreen(d.chain, 1.0).x;
  });
  std::vector<std::uint8_t> rgba;
  context.readPixels(rgba);
  // Half-way down the first plot, the marker columns carry their colours.
  const float font = 13.0f;
  const int row = static_cast<int>(0.5f * font + 1.15f * font + 0.4f * font + 0.25f * (kH - 3.0f * font));
  auto pixel = [&](int col, int r) {
    const std::size_t k = 4 * (static_cast<std::size_t>(r) * kW + static_cast<std::size_t>(col));
    return std::array<int, 3>{rgba[k], rgba[k + 1], rgba[k + 2]};
  };
  bool red = false, green = false;
  for (int dy = -6; dy <= 6; ++dy) {  // the chain marker is dashed (5 px on, 5 off)
    for (int dx = -2; dx <= 2; ++dx) {
      const auto p = pixel(static_cast<int>(std::lround(peakColumn)) + dx, row + dy);
      red = red || (p[0] > 200 && p[1] < 140 && p[2] < 140);
      const auto q = pixel(static_cast<int>(std::lround(chainColumn)) + dx, row + dy);
      green = green || (q[1] > 180 && q[0] < 200 && q[2] < 180);
    }
  }
  EXPECT_TRUE(red) << "no red peak marker at column " << peakColumn << " (row " << row << ")";
  EXPECT_TRUE(green) << "no green chain marker at column " << chainColumn;
  // The second frequency axis, in Hz for the chosen grain diameter, is drawn in amber under each plot.
  std::size_t amber = 0;
  for (int r = 0; r < kH; ++r) {
    for (int c = 0; c < kW; ++c) {
      const auto p = pixel(c, r);
      amber += p[0] > 240 && p[1] > 194 && p[1] < 208 && p[2] > 110 && p[2] < 132;
    }
  }
  EXPECT_GT(amber, 200u) << "no Hz axis";
}

TEST(Figure, APngPlotHasItsSizeAndItsCurveWhereTheAxesPutIt) {
  // A log-log line y = x^2 drawn in pure green into a 400x300 figure: the PNG decodes (libav, as any reader
  // would) to 400x300 with the curve's colour at the pixel where the plot maps (0.01, 1e-4), and the
  // background elsewhere.
  const auto path = std::filesystem::temp_directory_path() / ("booming_figure_" + std::to_string(::getpid()) + ".png");
  std::vector<double> x, y;
  for (double v = 1e-3; v <= 1.0001; v *= 1.05) {
    x.push_back(v);
    y.push_back(v * v);
  }
  ImVec2 onCurve, offCurve;
  writeFigure(path, 400, 300, [&](ImVec2 size) {
    Plot plot(ImGui::GetForegroundDrawList(), ImVec2(0, 0), size, Axis{1e-3, 1.0, true, "x"}, Axis{1e-6, 1.0, true, "y"}, "y = x^2");
    plot.line(x, y, IM_COL32(0, 255, 0, 255), 3.0f);
    onCurve = plot.toScreen(0.01, 1e-4);
    offCurve = plot.toScreen(0.01, 0.5);
  });
  const render::DecodedVideo png = render::decodeVideo(path, true);
  std::filesystem::remove(path);
  ASSERT_EQ(png.width, 400);
  ASSERT_EQ(png.height, 300);
  ASSERT_EQ(png.rgba.size(), 1u);
  const auto at = [&](ImVec2 p) {
    const std::size_t k = 4 * (static_cast<std::size_t>(p.y) * 400 + static_cast<std::size_t>(p.x));
    return std::array<int, 3>{png.rgba[0][k], png.rgba[0][k + 1], png.rgba[0][k + 2]};
  };
  const auto on = at(onCurve), off = at(offCurve);
  EXPECT_GT(on[1], 200);
  EXPECT_LT(on[0], 80);
  EXPECT_LT(off[1], 80) << "the curve is not only where it belongs";
}

TEST(Plot, NiceTicksAreRoundNumbers) {
  const auto linear = niceTicks(Axis{0.0, 25.0, false, ""}, 5);
  ASSERT_FALSE(linear.empty());
  EXPECT_DOUBLE_EQ(linear[1] - linear[0], 5.0);
  const auto log = niceTicks(Axis{1e-6, 1.0, true, ""}, 7);
  EXPECT_DOUBLE_EQ(log.front(), 1e-6);
  EXPECT_DOUBLE_EQ(log.back(), 1.0);
}

}  // namespace
}  // namespace booming::ui

#include "spectrum_panel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "plot.hpp"
#include "ui/palette.hpp"

namespace booming::ui {

namespace {


Axis powerAxis(const std::vector<double>& f, const std::vector<double>& p, double fmax) {
  double hi = 0.0;
  for (std::size_t k = 1; k < f.size() && k < p.size(); ++k) {
    if (f[k] <= fmax) hi = std::max(hi, p[k]);
  }
  if (!(hi > 0.0)) hi = 1.0;
  const double top = std::pow(10.0, std::ceil(std::log10(hi)));
  return Axis{top * 1e-6, top, true, ""};
}

std::string hz(double f, double hertzPerUnit) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2f (%.0f Hz)", f, f * hertzPerUnit);
  return text;
}

void spectrumPlot(ImDrawList* list, ImVec2 at, ImVec2 size, const SpectrumPanelData& d,
                  const std::vector<double>& power, double peak, ImU32 colour, const std::string& title,
                  const std::string& peakName) {
  char unit[64];
  std::snprintf(unit, sizeof unit, "Hz at d = %.0f um", d.diameter * 1e6);
  const Axis x{0.0, d.maxFrequency, false, "frequency, sqrt(g/d)", d.hertzPerUnit, unit};
  Plot plot(list, at, size, x, powerAxis(d.frequency, power, d.maxFrequency), title);
  if (d.chain > 0.0) plot.marker(d.chain, palette::kModel, "chain " + hz(d.chain, d.hertzPerUnit), true, 0.0f);
  if (d.chain > 0.0) plot.marker(2.0 * d.chain, palette::kModel, "2x chain", true, 1.0f);
  plot.line(d.frequency, power, colour);
  if (peak > 0.0) plot.marker(peak, palette::kPeak, peakName + " " + hz(peak, d.hertzPerUnit), false, 2.2f);
}

}  // namespace

void drawSpectrumPanel(ImVec2 topLeft, ImVec2 size, const SpectrumPanelData& d) {
  ImDrawList* list = ImGui::GetForegroundDrawList();
  const float font = ImGui::GetFontSize();
  list->AddRectFilled(topLeft, ImVec2(topLeft.x + size.x, topLeft.y + size.y), palette::kBackground);
  float y = topLeft.y + 0.5f * font;
  for (const auto& line : d.overlay) {
    list->AddText(ImVec2(topLeft.x + 0.6f * font, y), palette::kText, line.c_str());
    y += 1.15f * font;
  }
  if (d.colourRange > 0.0) {
    // The colour bar of the bed's grains, the diverging map of render/colormap (blue, white, red).
    const float x0 = topLeft.x + 0.6f * font, x1 = topLeft.x + size.x - 0.6f * font;
    const float xm = 0.5f * (x0 + x1);
    const ImU32 blue = IM_COL32(33, 102, 172, 255), white = IM_COL32(247, 247, 247, 255), red = IM_COL32(178, 24, 43, 255);
    list->AddRectFilledMultiColor(ImVec2(x0, y), ImVec2(xm, y + font), blue, white, white, blue);
    list->AddRectFilledMultiColor(ImVec2(xm, y), ImVec2(x1, y + font), white, red, red, white);
    char low[48], high[48];
    std::snprintf(low, sizeof low, "%.2g", -d.colourRange);
    std::snprintf(high, sizeof high, "+%.2g", d.colourRange);
    const ImU32 text = IM_COL32(230, 230, 230, 255);
    list->AddText(ImVec2(x0, y + 1.05f * font), text, low);
    list->AddText(ImVec2(xm - 0.3f * font, y + 1.05f * font), text, "0");
    list->AddText(ImVec2(x1 - ImGui::CalcTextSize(high).x, y + 1.05f * font), text, high);
    const std::string label = d.colourLabel;
    list->AddText(ImVec2(xm - 0.5f * ImGui::CalcTextSize(label.c_str()).x, y + 2.1f * font), text, label.c_str());
    y += 3.3f * font;
  }
  y += 0.4f * font;
  const float plotHeight = 0.5f * (topLeft.y + size.y - y) - 0.2f * font;
  char title[128];
  std::snprintf(title, sizeof title, "spectrum of the bed's mean vz");
  spectrumPlot(list, ImVec2(topLeft.x, y), ImVec2(size.x, plotHeight), d, d.powerVz, d.peakVz, palette::kVz, title, "f_v");
  y += plotHeight + 0.4f * font;
  spectrumPlot(list, ImVec2(topLeft.x, y), ImVec2(size.x, plotHeight), d, d.powerKe, d.peakKe, palette::kKe,
               "spectrum of the KE (2 f_v if harmonic)", "KE peak");
}

}  // namespace booming::ui

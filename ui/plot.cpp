#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "plot_layout.hpp"

namespace booming::ui {

namespace {

TextWidth measured() {
  return [](const std::string& s) { return ImGui::CalcTextSize(s.c_str()).x; };
}

}  // namespace

std::vector<double> niceTicks(const Axis& a, int count) {
  std::vector<double> ticks;
  if (!(a.max > a.min)) return ticks;
  if (a.log) {
    const int from = static_cast<int>(std::ceil(std::log10(a.min)));
    const int to = static_cast<int>(std::floor(std::log10(a.max)));
    const int step = std::max(1, (to - from + 1) / std::max(count, 1));
    for (int e = from; e <= to; e += step) ticks.push_back(std::pow(10.0, e));
    return ticks;
  }
  const double raw = (a.max - a.min) / std::max(count, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / magnitude;
  const double step = (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * magnitude;
  for (double v = std::ceil(a.min / step) * step; v <= a.max + 1e-9 * step; v += step) ticks.push_back(v);
  return ticks;
}

Plot::Plot(ImDrawList* list, ImVec2 topLeft, ImVec2 size, Axis x, Axis y, const std::string& title)
    : m_list(list), m_x(std::move(x)), m_y(std::move(y)) {
  const float font = ImGui::GetFontSize();
  const TextWidth width = measured();
  // The title wrapped to the plot's width; the data area starts below its lines.
  const std::vector<std::string> titleLines = wrapText(title, size.x - 1.0f * font, width);
  // The y axis' label stands on a line of its own above the data area, at its left.
  const float titleHeight = (static_cast<float>(std::max<std::size_t>(1, titleLines.size())) + (m_y.label.empty() ? 0.6f : 1.7f)) * font;
  const bool secondary = m_x.secondaryScale > 0.0 && !m_x.log;
  // The y labels' column is as wide as its widest label.
  const float top = topLeft.y + titleHeight;
  const float bottom = topLeft.y + size.y - (secondary ? 3.7f : 2.6f) * font;
  std::vector<Tick> yTicks = layoutTicks(m_y.min, m_y.max, m_y.log, bottom - top, false, font, width, 8.0f, 6);
  float yLabels = 0.0f;
  for (const auto& t : yTicks) yLabels = std::max(yLabels, width(t.label));
  m_min = ImVec2(topLeft.x + yLabels + 0.8f * font, top);
  m_max = ImVec2(topLeft.x + size.x - 0.8f * font, bottom);
  const ImU32 frame = IM_COL32(200, 200, 200, 255);
  const ImU32 grid = IM_COL32(70, 72, 78, 255);
  list->AddRectFilled(m_min, m_max, IM_COL32(24, 26, 30, 255));
  for (std::size_t k = 0; k < titleLines.size(); ++k) {
    list->AddText(ImVec2(topLeft.x + 0.5f * font, topLeft.y + static_cast<float>(k) * font), IM_COL32(235, 235, 235, 255),
                  titleLines[k].c_str());
  }
  for (const Tick& t : layoutTicks(m_x.min, m_x.max, m_x.log, m_max.x - m_min.x, true, font, width, 1.0f * font, 9)) {
    const float px = toScreen(t.value, m_y.min).x;
    list->AddLine(ImVec2(px, m_min.y), ImVec2(px, m_max.y), grid);
    const float w = width(t.label);
    const float at = std::clamp(px - 0.5f * w, m_min.x - 0.5f * w, m_max.x + 0.8f * font - w);
    list->AddText(ImVec2(at, m_max.y + 0.2f * font), frame, t.label.c_str());
  }
  for (const Tick& t : yTicks) {
    const float py = toScreen(m_x.min, t.value).y;
    list->AddLine(ImVec2(m_min.x, py), ImVec2(m_max.x, py), grid);
    list->AddText(ImVec2(m_min.x - width(t.label) - 0.3f * font, py - 0.5f * font), frame, t.label.c_str());
  }
  list->AddRect(m_min, m_max, frame);
  if (!m_y.label.empty()) list->AddText(ImVec2(topLeft.x + 0.5f * font, m_min.y - 1.15f * font), frame, m_y.label.c_str());
  float labelRow = 1.3f;
  if (secondary) {
    // The second unit's round numbers (with its prefix: "1.5 kHz"), placed where they fall on the first axis.
    // Its ticks carry the unit's first word with a prefix ("1 kHz"); the whole unit ("Hz at d = 200 um") stands
    // at the right of the label row.
    const ImU32 colour = IM_COL32(255, 200, 120, 255);
    const std::string tickUnit = m_x.secondaryUnit.substr(0, m_x.secondaryUnit.find(' '));
    for (const Tick& t : layoutTicks(m_x.min * m_x.secondaryScale, m_x.max * m_x.secondaryScale, false, m_max.x - m_min.x, true,
                                     font, width, 1.0f * font, 7, tickUnit)) {
      const float px = toScreen(t.value / m_x.secondaryScale, m_y.min).x;
      list->AddLine(ImVec2(px, m_max.y), ImVec2(px, m_max.y + 0.3f * font), colour, 2.0f);
      const float w = width(t.label);
      const float at = std::clamp(px - 0.5f * w, m_min.x - 0.5f * w, m_max.x + 0.8f * font - w);
      list->AddText(ImVec2(at, m_max.y + 1.2f * font), colour, t.label.c_str());
    }
    labelRow = 2.4f;
    list->AddText(ImVec2(m_max.x - width(m_x.secondaryUnit), m_max.y + labelRow * font), colour, m_x.secondaryUnit.c_str());
  }
  // The x label centred, or at the left when the second unit's caption takes the right.
  const float xs = width(m_x.label);
  list->AddText(ImVec2(secondary ? m_min.x : 0.5f * (m_min.x + m_max.x - xs), m_max.y + labelRow * font), frame, m_x.label.c_str());
}

double Plot::normal(const Axis& a, double v) const {
  if (a.log) {
    const double lo = std::log10(a.min), hi = std::log10(a.max);
    return (std::log10(std::max(v, a.min * 1e-3)) - lo) / (hi - lo);
  }
  return (v - a.min) / (a.max - a.min);
}

ImVec2 Plot::toScreen(double x, double y) const {
  const double nx = std::clamp(normal(m_x, x), 0.0, 1.0);
  const double ny = std::clamp(normal(m_y, y), 0.0, 1.0);
  return ImVec2(m_min.x + static_cast<float>(nx) * (m_max.x - m_min.x),
                m_max.y - static_cast<float>(ny) * (m_max.y - m_min.y));
}

void Plot::line(const std::vector<double>& x, const std::vector<double>& y, ImU32 colour, float thickness) {
  // A non-finite value breaks the line (a missing bin is not joined across).
  std::vector<ImVec2> points;
  const auto flush = [&] {
    if (points.size() >= 2) {
      m_list->PushClipRect(m_min, m_max, true);
      m_list->AddPolyline(points.data(), static_cast<int>(points.size()), colour, ImDrawFlags_None, thickness);
      m_list->PopClipRect();
    }
    points.clear();
  };
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k) {
    if (!std::isfinite(x[k]) || !std::isfinite(y[k]) || (m_y.log && !(y[k] > 0.0)) || (m_x.log && !(x[k] > 0.0))) {
      flush();
      continue;
    }
    if (x[k] < m_x.min || x[k] > m_x.max) continue;
    points.push_back(toScreen(x[k], y[k]));
    m_drawn.push_back(points.back().x);
    m_drawn.push_back(points.back().y);
  }
  flush();
}

void Plot::dot(double x, double y, ImU32 colour, float radius, bool filled) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  const ImVec2 c = toScreen(x, y);
  if (filled) m_list->AddCircleFilled(c, radius, colour);
  else m_list->AddCircle(c, radius, colour, 0, 2.0f);
  m_drawn.push_back(c.x);
  m_drawn.push_back(c.y);
}

void Plot::marker(double x, ImU32 colour, const std::string& label, bool dashed, float labelRow) {
  if (x < m_x.min || x > m_x.max) return;
  const float px = toScreen(x, m_y.min).x;
  if (dashed) {
    for (float y = m_min.y; y < m_max.y; y += 10.0f) {
      m_list->AddLine(ImVec2(px, y), ImVec2(px, std::min(y + 5.0f, m_max.y)), colour, 2.0f);
    }
  } else {
    m_list->AddLine(ImVec2(px, m_min.y), ImVec2(px, m_max.y), colour, 2.0f);
  }
  const ImVec2 s = ImGui::CalcTextSize(label.c_str());
  const float lx = std::min(px + 4.0f, m_max.x - s.x - 2.0f);
  m_list->AddText(ImVec2(lx, m_min.y + 2.0f + labelRow * ImGui::GetFontSize()), colour, label.c_str());
  for (float y = m_min.y; y < m_max.y; y += 4.0f) {
    m_drawn.push_back(px);
    m_drawn.push_back(y);
  }
}

void Plot::legend(const std::vector<std::pair<std::string, ImU32>>& entries) {
  const float font = ImGui::GetFontSize();
  float textWidth = 0.0f;
  for (const auto& e : entries) textWidth = std::max(textWidth, ImGui::CalcTextSize(e.first.c_str()).x);
  const float w = textWidth + 2.6f * font, h = font * (static_cast<float>(entries.size()) + 0.4f);
  // Inside the data area, in the corner that hides the fewest of the points drawn so far, on a backing box.
  const int corner = leastCoveredCorner(m_min.x, m_min.y, m_max.x, m_max.y, w, h, m_drawn);
  const float x0 = corner % 2 == 0 ? m_max.x - 4.0f - w : m_min.x + 4.0f;
  const float y0 = corner < 2 ? m_min.y + 4.0f : m_max.y - 4.0f - h;
  m_list->AddRectFilled(ImVec2(x0, y0), ImVec2(x0 + w, y0 + h), IM_COL32(24, 26, 30, 220), 3.0f);
  m_list->AddRect(ImVec2(x0, y0), ImVec2(x0 + w, y0 + h), IM_COL32(90, 92, 98, 255), 3.0f);
  float y = y0 + 0.2f * font;
  for (const auto& [text, colour] : entries) {
    m_list->AddLine(ImVec2(x0 + 0.3f * font, y + 0.5f * font), ImVec2(x0 + 1.8f * font, y + 0.5f * font), colour, 3.0f);
    m_list->AddText(ImVec2(x0 + 2.2f * font, y), IM_COL32(230, 230, 230, 255), text.c_str());
    y += font;
  }
}

void colourBar(ImDrawList* list, ImVec2 topLeft, ImVec2 size, double min, double max, bool log, const std::string& label,
               const std::function<ImU32(double)>& colourOf) {
  const float font = ImGui::GetFontSize();
  const int steps = std::max(2, static_cast<int>(size.y / 2.0f));
  for (int k = 0; k < steps; ++k) {
    const double f = (k + 0.5) / steps;
    const float y0 = topLeft.y + size.y * (1.0f - static_cast<float>(k + 1) / static_cast<float>(steps));
    const float y1 = topLeft.y + size.y * (1.0f - static_cast<float>(k) / static_cast<float>(steps));
    list->AddRectFilled(ImVec2(topLeft.x, y0), ImVec2(topLeft.x + size.x, y1 + 0.5f), colourOf(f));
  }
  list->AddRect(topLeft, ImVec2(topLeft.x + size.x, topLeft.y + size.y), IM_COL32(200, 200, 200, 255));
  const TextWidth width = measured();
  for (const Tick& t : layoutTicks(min, max, log, size.y, false, font, width, 8.0f, 6)) {
    const double n = log ? (std::log10(t.value) - std::log10(min)) / (std::log10(max) - std::log10(min)) : (t.value - min) / (max - min);
    const float y = topLeft.y + size.y * (1.0f - static_cast<float>(n));
    list->AddLine(ImVec2(topLeft.x + size.x, y), ImVec2(topLeft.x + size.x + 4.0f, y), IM_COL32(200, 200, 200, 255));
    list->AddText(ImVec2(topLeft.x + size.x + 6.0f, y - 0.5f * font), IM_COL32(200, 200, 200, 255), t.label.c_str());
  }
  list->AddText(ImVec2(topLeft.x, topLeft.y - 1.2f * font), IM_COL32(200, 200, 200, 255), label.c_str());
}

}  // namespace booming::ui

#include "plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace booming::ui {

namespace {

std::string tickLabel(double v, bool log) {
  char text[32];
  if (log) {
    std::snprintf(text, sizeof text, "1e%d", static_cast<int>(std::lround(std::log10(v))));
  } else if (std::abs(v) >= 1000 || (std::abs(v) < 0.01 && v != 0.0)) {
    std::snprintf(text, sizeof text, "%.0e", v);
  } else {
    std::snprintf(text, sizeof text, "%g", v);
  }
  return text;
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
  m_min = ImVec2(topLeft.x + 4.2f * font, topLeft.y + 1.6f * font);
  const bool secondary = m_x.secondaryScale > 0.0 && !m_x.log;
  m_max = ImVec2(topLeft.x + size.x - 0.8f * font, topLeft.y + size.y - (secondary ? 3.7f : 2.6f) * font);
  const ImU32 frame = IM_COL32(200, 200, 200, 255);
  const ImU32 grid = IM_COL32(70, 72, 78, 255);
  list->AddRectFilled(m_min, m_max, IM_COL32(24, 26, 30, 255));
  list->AddText(ImVec2(topLeft.x + 0.5f * font, topLeft.y), IM_COL32(235, 235, 235, 255), title.c_str());
  for (double t : niceTicks(m_x, 5)) {
    const float px = toScreen(t, m_y.log ? m_y.min : m_y.min).x;
    list->AddLine(ImVec2(px, m_min.y), ImVec2(px, m_max.y), grid);
    const std::string label = tickLabel(t, m_x.log);
    const ImVec2 s = ImGui::CalcTextSize(label.c_str());
    list->AddText(ImVec2(px - 0.5f * s.x, m_max.y + 0.2f * font), frame, label.c_str());
  }
  for (double t : niceTicks(m_y, 4)) {
    const float py = toScreen(m_x.min, t).y;
    list->AddLine(ImVec2(m_min.x, py), ImVec2(m_max.x, py), grid);
    const std::string label = tickLabel(t, m_y.log);
    const ImVec2 s = ImGui::CalcTextSize(label.c_str());
    list->AddText(ImVec2(m_min.x - s.x - 0.3f * font, py - 0.5f * s.y), frame, label.c_str());
  }
  list->AddRect(m_min, m_max, frame);
  float labelRow = 1.3f;
  if (secondary) {
    // The second unit's round numbers, placed where they fall on the first unit's axis, with short ticks.
    const Axis other{m_x.min * m_x.secondaryScale, m_x.max * m_x.secondaryScale, false, ""};
    const ImU32 colour = IM_COL32(255, 200, 120, 255);
    for (double t : niceTicks(other, 5)) {
      const float px = toScreen(t / m_x.secondaryScale, m_y.min).x;
      list->AddLine(ImVec2(px, m_max.y), ImVec2(px, m_max.y + 0.3f * font), colour, 2.0f);
      const std::string label = tickLabel(t, false);
      const ImVec2 s = ImGui::CalcTextSize(label.c_str());
      list->AddText(ImVec2(px - 0.5f * s.x, m_max.y + 1.2f * font), colour, label.c_str());
    }
    labelRow = 2.4f;
    const std::string unit = m_x.secondaryUnit;
    const ImVec2 us = ImGui::CalcTextSize(unit.c_str());
    list->AddText(ImVec2(m_max.x - us.x, m_max.y + labelRow * font), colour, unit.c_str());
  }
  const ImVec2 xs = ImGui::CalcTextSize(m_x.label.c_str());
  list->AddText(ImVec2(secondary ? m_min.x : 0.5f * (m_min.x + m_max.x - xs.x), m_max.y + labelRow * font), frame,
                m_x.label.c_str());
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
  std::vector<ImVec2> points;
  points.reserve(x.size());
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k) {
    if (x[k] < m_x.min || x[k] > m_x.max) continue;
    points.push_back(toScreen(x[k], y[k]));
  }
  if (points.size() >= 2) {
    m_list->PushClipRect(m_min, m_max, true);
    m_list->AddPolyline(points.data(), static_cast<int>(points.size()), colour, ImDrawFlags_None, thickness);
    m_list->PopClipRect();
  }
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
}

void Plot::legend(const std::vector<std::pair<std::string, ImU32>>& entries) {
  const float font = ImGui::GetFontSize();
  float y = m_max.y - font * (static_cast<float>(entries.size()) + 0.3f);
  for (const auto& [text, colour] : entries) {
    const ImVec2 at(m_max.x - 11.0f * font, y);
    m_list->AddLine(ImVec2(at.x, at.y + 0.5f * font), ImVec2(at.x + 1.5f * font, at.y + 0.5f * font), colour, 3.0f);
    m_list->AddText(ImVec2(at.x + 2.0f * font, at.y), IM_COL32(230, 230, 230, 255), text.c_str());
    y += font;
  }
}

}  // namespace booming::ui

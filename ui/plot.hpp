#pragma once
// Small plots on Dear ImGui draw lists: a framed area with linear or log axes, "nice" ticks with labels,
// a second unit under the x axis, curves, vertical markers with labels, and a legend. Used by the video's spectrum panel.

#include <imgui.h>

#include <string>
#include <vector>

namespace booming::ui {

struct Axis {
  double min = 0.0;
  double max = 1.0;
  bool log = false;
  std::string label;
  // A second row of tick labels in other units (value x scale, e.g. Hz per sqrt(g/d)) under the first,
  // with its own round numbers; 0: none.
  double secondaryScale = 0.0;
  std::string secondaryUnit;
};

// Ticks at 1, 2, 5 x 10^k (linear) or at decades (log) inside [min, max].
std::vector<double> niceTicks(const Axis& axis, int approximateCount = 5);

class Plot {
 public:
  // The plot occupies [topLeft, topLeft + size] including its labels; the data area is inset.
  Plot(ImDrawList* list, ImVec2 topLeft, ImVec2 size, Axis x, Axis y, const std::string& title);
  void line(const std::vector<double>& x, const std::vector<double>& y, ImU32 colour, float thickness = 2.0f);
  void marker(double x, ImU32 colour, const std::string& label, bool dashed, float labelRow = 0.0f);
  void legend(const std::vector<std::pair<std::string, ImU32>>& entries);
  ImVec2 toScreen(double x, double y) const;
  ImVec2 dataMin() const { return m_min; }
  ImVec2 dataMax() const { return m_max; }

 private:
  double normal(const Axis& a, double v) const;
  ImDrawList* m_list;
  ImVec2 m_min, m_max;
  Axis m_x, m_y;
};

}  // namespace booming::ui

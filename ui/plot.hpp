#pragma once
// Small plots on Dear ImGui draw lists: a framed area with linear or log axes, ticks laid out by their labels'
// measured widths (plot_layout.hpp),
// a second unit under the x axis, curves, vertical markers with labels, and a legend. Used by the video's spectrum panel.

#include <imgui.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace booming::ui {

struct Axis {
  Axis(double min_ = 0.0, double max_ = 1.0, bool log_ = false, std::string label_ = {}, double secondaryScale_ = 0.0,
       std::string secondaryUnit_ = {})
      : min(min_), max(max_), log(log_), label(std::move(label_)), secondaryScale(secondaryScale_),
        secondaryUnit(std::move(secondaryUnit_)) {}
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
  // A curve; a non-finite value breaks it.
  void line(const std::vector<double>& x, const std::vector<double>& y, ImU32 colour, float thickness = 2.0f);
  // A point, filled or as a ring (counted, like the curves, when the legend finds its place).
  void dot(double x, double y, ImU32 colour, float radius = 5.0f, bool filled = true);
  void marker(double x, ImU32 colour, const std::string& label, bool dashed, float labelRow = 0.0f);
  // Inside the data area, in the corner that covers the fewest points drawn before it.
  void legend(const std::vector<std::pair<std::string, ImU32>>& entries);
  ImVec2 toScreen(double x, double y) const;
  ImVec2 dataMin() const { return m_min; }
  ImVec2 dataMax() const { return m_max; }

 private:
  double normal(const Axis& a, double v) const;
  ImDrawList* m_list;
  ImVec2 m_min, m_max;
  Axis m_x, m_y;
  std::vector<float> m_drawn;  // screen points of what was drawn (x, y pairs)
};

// A vertical colour bar at topLeft of size (the scale from min at the bottom to max at the top, `colourOf`
// taking 0..1), ticks and labels at its right, `label` above it.
void colourBar(ImDrawList* list, ImVec2 topLeft, ImVec2 size, double min, double max, bool log, const std::string& label,
               const std::function<ImU32(double)>& colourOf);

}  // namespace booming::ui

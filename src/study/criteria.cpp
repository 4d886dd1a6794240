#include "study/criteria.hpp"

#include <cmath>
#include <limits>

namespace booming::study {

std::string toString(FlowState s) {
  switch (s) {
    case FlowState::Running: return "running";
    case FlowState::Stopped: return "stops";
    case FlowState::Steady: return "flows";
    case FlowState::Undecided: return "undecided";
    case FlowState::Drifted: return "drifted";
  }
  return "?";
}

double trendPerWindow(const std::vector<Window>& w, int n) {
  if (n < 2 || static_cast<int>(w.size()) < n) return kNaN;
  const std::size_t first = w.size() - static_cast<std::size_t>(n);
  double sx = 0.0, sy = 0.0;
  for (int k = 0; k < n; ++k) {
    sx += k;
    sy += w[first + k].meanVx;
  }
  const double mx = sx / n, my = sy / n;
  double sxy = 0.0, sxx = 0.0;
  for (int k = 0; k < n; ++k) {
    sxy += (k - mx) * (w[first + k].meanVx - my);
    sxx += (k - mx) * (k - mx);
  }
  return std::abs(my) > 0.0 ? sxy / sxx / my : kNaN;
}

double frictionExcess(const std::vector<Window>& w, int n) {
  if (n < 1 || static_cast<int>(w.size()) < n) return kNaN;
  double sum = 0.0;
  for (std::size_t k = w.size() - static_cast<std::size_t>(n); k < w.size(); ++k) {
    if (!std::isfinite(w[k].friction) || !(w[k].tanTheta > 0.0)) return kNaN;
    sum += w[k].friction / w[k].tanTheta;
  }
  return sum / n - 1.0;
}

FlowState judge(const std::vector<Window>& w, const SteadyRule& rule) {
  if (w.empty()) return FlowState::Running;
  if (w.back().finalVx < rule.stopSpeed) return FlowState::Stopped;
  if (static_cast<int>(w.size()) >= std::max(rule.minimumWindows, rule.trendWindows)) {
    const double trend = trendPerWindow(w, rule.trendWindows);
    const double friction = frictionExcess(w, rule.trendWindows);
    // An infinite tolerance does not ask for the friction (the smoke plan's beds are too thin for a bulk).
    const bool balanced = std::isinf(rule.frictionTolerance) || std::abs(friction) < rule.frictionTolerance;
    if (std::abs(trend) < rule.trendPerWindow && balanced) return FlowState::Steady;
  }
  double length = 0.0;
  for (const Window& x : w) length += x.end - x.start;
  return length >= rule.cap - 1e-6 ? FlowState::Undecided : FlowState::Running;
}

double halvesChange(const Window& r) {
  return std::abs(r.firstHalfVx) > 0.0 ? (r.secondHalfVx - r.firstHalfVx) / r.firstHalfVx : kNaN;
}

}  // namespace booming::study

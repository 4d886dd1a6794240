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
  // A window's series spans its length less one sample interval (its first sample comes one interval after its
  // start): 16 windows of 25 measure 399.94. Half a sqrt(d/g) of slack makes the cap 16 windows, not 17.
  double length = 0.0;
  for (const Window& x : w) length += x.end - x.start;
  return length >= rule.cap - 0.5 ? FlowState::Undecided : FlowState::Running;
}

FlowState judgeInOrder(const std::vector<Window>& w, const SteadyRule& rule) {
  for (std::size_t k = 1; k <= w.size(); ++k) {
    const FlowState s = judge(std::vector<Window>(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(k)), rule);
    if (s != FlowState::Running) return s;
  }
  return FlowState::Running;
}

double halvesChange(const Window& r) {
  return std::abs(r.firstHalfVx) > 0.0 ? (r.secondHalfVx - r.firstHalfVx) / r.firstHalfVx : kNaN;
}

}  // namespace booming::study

#include "study/repose.hpp"

#include <algorithm>
#include <cmath>

namespace booming::study {

namespace {

// Grid index of an angle.
long gridIndex(double theta, const ReposeSearch& s) { return std::lround((theta - s.first) / s.step); }
double gridAngle(long k, const ReposeSearch& s) { return s.first + static_cast<double>(k) * s.step; }

bool tried(const std::vector<Trial>& trials, long k, const ReposeSearch& s) {
  return std::any_of(trials.begin(), trials.end(), [&](const Trial& t) { return gridIndex(t.theta, s) == k; });
}

struct Extremes {
  std::optional<long> stops, flows;  // highest stopping, lowest flowing grid index
  long lowest = 0, highest = 0;      // of every trial
};

Extremes extremesOf(const std::vector<Trial>& trials, const ReposeSearch& s) {
  Extremes e;
  e.lowest = gridIndex(trials.front().theta, s);
  e.highest = e.lowest;
  for (const Trial& t : trials) {
    const long k = gridIndex(t.theta, s);
    e.lowest = std::min(e.lowest, k);
    e.highest = std::max(e.highest, k);
    if (t.outcome == FlowState::Stopped) e.stops = std::max(e.stops.value_or(k), k);
    if (t.outcome == FlowState::Steady) e.flows = std::min(e.flows.value_or(k), k);
  }
  return e;
}

}  // namespace

Bracket bracketOf(const std::vector<Trial>& trials, const ReposeSearch& s) {
  Bracket b;
  if (trials.empty()) return b;
  const Extremes e = extremesOf(trials, s);
  if (!e.stops || !e.flows) return b;
  if (*e.stops >= *e.flows) {
    b.found = b.overlap = true;
    b.stops = gridAngle(*e.stops, s);
    b.flows = gridAngle(*e.flows, s);
    return b;
  }
  for (long k = *e.stops + 1; k < *e.flows; ++k) {
    if (!tried(trials, k, s)) return b;
  }
  b.found = true;
  b.stops = gridAngle(*e.stops, s);
  b.flows = gridAngle(*e.flows, s);
  return b;
}

std::vector<double> nextCandidates(const std::vector<Trial>& trials, const ReposeSearch& s) {
  if (trials.empty()) return {s.first, s.first + s.step};
  if (std::any_of(trials.begin(), trials.end(), [](const Trial& t) { return t.outcome == FlowState::Running; })) return {};
  if (bracketOf(trials, s).found || static_cast<int>(trials.size()) >= s.maxTrials) return {};
  const Extremes e = extremesOf(trials, s);
  std::vector<long> next;
  if (!e.stops && !e.flows) {
    next = {e.lowest - 1, e.highest + 1};
  } else if (!e.stops) {
    next = {e.lowest - 1};
  } else if (!e.flows) {
    next = {e.highest + 1};
  } else if (*e.stops < *e.flows) {
    // The untried grid angle nearest the middle of the gap.
    const double middle = 0.5 * static_cast<double>(*e.stops + *e.flows);
    std::optional<long> best;
    for (long k = *e.stops + 1; k < *e.flows; ++k) {
      if (!tried(trials, k, s) && (!best || std::abs(k - middle) < std::abs(*best - middle))) best = k;
    }
    if (best) next = {*best};
  }
  std::vector<double> angles;
  for (long k : next) {
    if (static_cast<int>(trials.size() + angles.size()) < s.maxTrials) angles.push_back(gridAngle(k, s));
  }
  return angles;
}

}  // namespace booming::study

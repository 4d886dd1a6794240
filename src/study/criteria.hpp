#pragma once
// When a flow has stopped, when it is steady, and what a run of it ended as: the rules of the study, stated
// once and applied to the windows (segments) of an equilibrating flow. Pure functions of data: unit-tested.
// Units: speeds in sqrt(g d), times in sqrt(d/g).

#include <limits>
#include <string>
#include <vector>

namespace booming::study {

// An unmeasured number in the study's data.
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One window (segment) of a flow: what the study keeps of it (window.json in its folder).
struct Window {
  double start = 0.0, end = 0.0;  // the window's run-stage time span, sqrt(d/g)
  double meanVx = 0.0;            // mean vx_bed over the window, sqrt(g d)
  double finalVx = 0.0;           // mean |vx_bed| over the window's last 2 sqrt(d/g)
  double friction = 0.0;          // the bulk's -sigma_xz / sigma_zz over the window (NaN: not measured)
  double tanTheta = 0.0;          // tan of the window's inclination
  double firstHalfVx = 0.0, secondHalfVx = 0.0;  // mean vx_bed over each half of the window
};

// The rule (its numbers are ours, from the design: docs/reproduce).
struct SteadyRule {
  double stopSpeed = 1e-2;          // stopped: the last 2 sqrt(d/g) of a window below this mean |vx_bed|
  int trendWindows = 4;             // steady: over the last trendWindows windows (100 sqrt(d/g) of 25) ...
  double trendPerWindow = 0.005;    // ... the least-squares trend of the window means below this fraction per window,
  double frictionTolerance = 0.005; // ... and their mean -sigma_xz / sigma_zz within this fraction of tan theta
  int minimumWindows = 5;           // never judged steady before this many windows (the first one holds the change)
  double cap = 400.0;               // sqrt(d/g): a flow neither stopped nor steady by then is undecided
  double halvesTolerance = 0.02;    // a record is steady when its halves' mean vx_bed differ by less than this
  int recordAttempts = 3;           // a flow whose record drifts (halves) equilibrates on at the default accuracy and is
                                    // recorded again, up to this many records in all (ours)
};

// Drifted: judged steady by its windows, but each of its records drifted (halves beyond the tolerance): a transient.
enum class FlowState { Running, Stopped, Steady, Undecided, Drifted };
std::string toString(FlowState s);

// The least-squares slope of the last `n` window means, over their mean (fraction per window); NaN if fewer.
double trendPerWindow(const std::vector<Window>& windows, int n);
// The mean friction over tan theta minus 1 over the last `n` windows (NaN if any is unmeasured or fewer).
double frictionExcess(const std::vector<Window>& windows, int n);
// What the windows so far say: Stopped as soon as a window ends at rest; Steady once the trend and the
// friction both pass (after minimumWindows); Undecided once their total length reaches the cap; else Running.
FlowState judge(const std::vector<Window>& windows, const SteadyRule& rule);
// The state at the first window where judge() decides (the windows as they were run, one by one); Running if none
// does. Windows run past that point (an earlier rule's, e.g. a cap one window later) do not change it.
FlowState judgeInOrder(const std::vector<Window>& windows, const SteadyRule& rule);
// The record's halves: (second - first) / first of the mean vx_bed.
double halvesChange(const Window& record);

}  // namespace booming::study

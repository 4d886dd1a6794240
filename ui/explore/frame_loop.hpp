#pragma once
// The explorer's frame loop: every frame asks each backend for its input, draws, and hands the frame to each
// backend; the state goes to them (and to a file) 4 times a second.
#include <filesystem>
#include <vector>

#include "ui/explore/backend.hpp"
#include "ui/explore/explorer.hpp"

namespace booming::ui::explore {

struct LoopOptions {
  // Lockstep (a script): every frame is this many seconds after the last, whatever the wall clock says, and
  // frames follow each other at once. 0: wall time, at most kMaxFps frames a second.
  double frameSeconds = 0.0;
  double quitAfter = 0.0;               // wall seconds (0: until a backend closes or the explorer quits)
  std::filesystem::path stateFile;      // rewritten with the state 4 times a second when given
  bool endOnQuit = true;                // the explorer's quit (q, Escape) ends the loop (not a script's)
  static constexpr double kMaxFps = 60.0;  // the rest of the core is the simulation's
  static constexpr double kStateEvery = 0.25;  // wall seconds between states
};

// Runs frames until a backend closes, the explorer quits (endOnQuit), a stop signal arrives (run::stopSignal()) or
// quitAfter has passed. The backends' sounds: the first that plays one plays it; every one is offered it.
void runLoop(Explorer& explorer, const std::vector<Backend*>& backends, const LoopOptions& options);

}  // namespace booming::ui::explore

#pragma once
// The angle of repose of a bed, measured: a steady flow lowered to candidate angles on a grid, each run until
// it stops or is steady (criteria.hpp); the bracket is the highest angle seen to stop below the lowest seen to
// flow, with no untried grid angle between them. Near repose, whether a slow flow stops within the cap is partly
// chance: where a run stops above one that flows, the bracket is that overlap (the transition is not sharp there),
// between the lowest angle seen to flow and the highest seen to stop. Pure logic over the trials: unit-tested.

#include <cmath>
#include <optional>
#include <vector>

#include "study/criteria.hpp"

namespace booming::study {

struct Trial {
  double theta = 0.0;  // degrees
  FlowState outcome = FlowState::Running;
};

struct ReposeSearch {
  double first = 19.0;  // degrees: the first two candidates are first and first + step
  double step = 0.5;    // degrees: the grid
  int maxTrials = 8;
};

struct Bracket {
  bool found = false;
  bool overlap = false;             // a stop at or above a flow: stops >= flows
  double stops = 0.0, flows = 0.0;  // degrees: the bracket's ends, each seen in a run
  double angle() const { return 0.5 * (stops + flows); }
  double halfWidth() const { return 0.5 * std::abs(flows - stops); }
};

// The bracket the decided trials give (found only when no grid angle strictly between is left untried).
Bracket bracketOf(const std::vector<Trial>& trials, const ReposeSearch& search);
// The angles to run next (none while a trial is running, or once the bracket is found or maxTrials reached).
std::vector<double> nextCandidates(const std::vector<Trial>& trials, const ReposeSearch& search);

}  // namespace booming::study

#pragma once
// Where a run's bed rings by itself, and whether its peak there is a mode: the window rule `booming analyse`
// and `booming sonify` apply when no window is given, judged by the study's detection gate.

#include <filesystem>

#include "analysis/bed_modes.hpp"

namespace booming::study {

// The bed's lowest mode over `window`, or, with no window given, where the bed rings by itself: from 2 sqrt(d/g)
// after it came to rest when that part is long enough to resolve a mode at half the chain model's frequency
// (90 periods), else the whole record; windowRule says which, and the detection gate judges the peak.
analysis::BedModeReport analyseWhereItRings(const io::RunRecord& run, const analysis::AnalysisWindow& window);
// The same of the run in `dir`, loaded once.
analysis::BedModeReport analyseWhereItRings(const std::filesystem::path& dir, const analysis::AnalysisWindow& window);

}  // namespace booming::study

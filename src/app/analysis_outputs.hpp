#pragma once
// How `booming analyse` (and `booming sonify`) choose the window where the bed rings, and what analyse writes
// beside analysis.json: spectrum.h5 (analysis/spectrum_file.hpp) and, with the renderer built, the PNG plots
// (analysis/figures.hpp).

#include <filesystem>
#include <vector>

#include "analysis/bed_modes.hpp"
#include "analysis/spectrum_file.hpp"
#ifdef BOOMING_WITH_RENDER
#include "analysis/figures.hpp"
#endif

namespace booming::app {

// The bed's lowest mode over `window`, or, with no window given, where the bed rings by itself: from 2 sqrt(d/g)
// after it came to rest when that part is long enough to resolve a mode at half the chain model's frequency
// (90 periods), else the whole record; windowRule says which, and the study's detection gate judges the peak.
analysis::BedModeReport analyseWhereItRings(const std::filesystem::path& dir, const analysis::AnalysisWindow& window);

using analysis::writeSpectrumFile;

// The PNG files written into `dir` (none without the renderer).
inline std::vector<std::filesystem::path> writeAnalysisPlots(const std::filesystem::path& dir,
                                                             const analysis::BedModeReport& report) {
#ifdef BOOMING_WITH_RENDER
  return analysis::writeReportPlots(dir, report);
#else
  (void)dir;
  (void)report;
  return {};
#endif
}

}  // namespace booming::app

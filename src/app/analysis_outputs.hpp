#pragma once
// How `booming analyse` (and `booming sonify`) choose the window where the bed rings, and what analyse writes
// beside analysis.json: spectrum.h5 (analysis/spectrum_file.hpp) and, with the renderer built, the PNG plots
// (analysis/figures.hpp).

#include <filesystem>
#include <vector>

#include "analysis/bed_modes.hpp"
#include "analysis/spectrum_file.hpp"
#include "study/ringing.hpp"
#ifdef BOOMING_WITH_RENDER
#include "analysis/figures.hpp"
#endif

namespace booming::app {

using study::analyseWhereItRings;  // study/ringing.hpp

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

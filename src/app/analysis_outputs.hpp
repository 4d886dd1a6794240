#pragma once
// How `booming analyse` (and `booming sonify`) choose the window where the bed rings, and what analyse writes
// beside analysis.json: spectrum.h5 (the spectra, the coherence, the mode shape and the analysed window) and,
// with the renderer built, PNG plots: the kinetic energy against time with a zoomed inset, the spectra with the
// peak and the chain model marked, and the mode shape against the quarter wave.

#include <filesystem>
#include <vector>

#include "analysis/bed_modes.hpp"

namespace booming::app {

// The bed's lowest mode over `window`, or, with no window given, where the bed rings by itself: from 2 sqrt(d/g)
// after it came to rest when that part is long enough to resolve a mode at half the chain model's frequency
// (90 periods), else the whole record; windowRule says which, and the study's detection gate judges the peak.
analysis::BedModeReport analyseWhereItRings(const std::filesystem::path& dir, const analysis::AnalysisWindow& window);

void writeSpectrumFile(const std::filesystem::path& path, const analysis::BedModeReport& report);
// The PNG files written into `dir` (none without the renderer).
std::vector<std::filesystem::path> writeAnalysisPlots(const std::filesystem::path& dir, const analysis::BedModeReport& report);

}  // namespace booming::app

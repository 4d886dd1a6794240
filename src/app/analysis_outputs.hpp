#pragma once
// What `booming analyse` writes beside analysis.json: spectrum.h5 (the spectra, the coherence, the mode
// shape and the analysed window) and, with the renderer built, PNG plots: the kinetic energy against time
// with a zoomed inset, the spectra with the peak and the chain model marked, and the mode shape against the
// quarter wave.

#include <filesystem>
#include <vector>

#include "analysis/bed_modes.hpp"

namespace booming::app {

void writeSpectrumFile(const std::filesystem::path& path, const analysis::BedModeReport& report);
// The PNG files written into `dir` (none without the renderer).
std::vector<std::filesystem::path> writeAnalysisPlots(const std::filesystem::path& dir, const analysis::BedModeReport& report);

}  // namespace booming::app

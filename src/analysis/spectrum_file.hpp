#pragma once
// spectrum.h5 beside a run's analysis.json: the spectra, the coherence, the spectrogram, the mode shape and the
// analysed window of a BedModeReport, for plotting elsewhere.

#include <filesystem>

#include "analysis/bed_modes.hpp"

namespace booming::analysis {

// Writes `path` under a temporary name, then renames it (a write the system refuses leaves no file).
void writeSpectrumFile(const std::filesystem::path& path, const BedModeReport& report);

}  // namespace booming::analysis

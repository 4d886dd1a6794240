#pragma once
// The PNG plots of a bed's analysis (drawn offscreen by the ui module; target booming_analysis_figures, built
// with the renderer): the kinetic energy against time with a zoomed inset, the spectra with the peak and the
// chain model marked, the spectrogram with its ridge, the depth profiles, the mode shape against the quarter wave; and the
// paper's Fig. 4 (the Hertz estimate against the grain diameter).

#include <filesystem>
#include <vector>

#include "analysis/bed_modes.hpp"
#include "analysis/hertz.hpp"

namespace booming::analysis {

// Writes ke_time.png, spectra.png, spectrogram.png (two or more segments), profiles.png (two or more bins) and,
// unless the detection gate judged the peak no mode, mode_shape.png into `dir` (an older mode_shape.png of a
// peak judged no mode is removed); returns the files written.
std::vector<std::filesystem::path> writeReportPlots(const std::filesystem::path& dir, const BedModeReport& report);

// The paper's Fig. 4 as a PNG: kn d/mg from the Hertz law against d for nL = 10, 100, 500 and 1000, `diameter`
// (m) marked.
void writeHertzFigure(const std::filesystem::path& path, const Material& material, double diameter);

}  // namespace booming::analysis

#pragma once
// One point of a study (a sweep or the paper's reproduction): a scene run into its folder and analysed,
// unless that was done before (summary.json and analysis.json there); an interrupted run (state.h5 without
// summary.json) is resumed from its checkpoint.

#include <filesystem>
#include <string>

#include "analysis/bed_modes.hpp"
#include "scene/scene.hpp"

namespace booming::app {

// Returns "" or why the analysis failed (the run itself throws). `label` names the point in messages.
std::string runAndAnalyse(const scene::Scene& scene, const std::filesystem::path& dir,
                          const analysis::AnalysisWindow& window, bool force, const std::string& label);

}  // namespace booming::app

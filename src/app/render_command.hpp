#pragma once
// booming render: a run's trajectory.h5 as an MP4 video of the bed (OSMesa + libav).

#include <filesystem>
#include <optional>
#include <string>

namespace booming::app {

struct RenderOptions {
  std::filesystem::path dir;
  std::filesystem::path output;      // default DIR/<scene>.mp4
  std::string camera = "side";
  std::string colour = "vz";
  std::string size = "1280x720";
  int fps = 30;
  std::optional<double> range;       // colour range (sqrt(gd) or d); default robust 98th percentile
  float orbit = 0.0f;                // degrees
  float zoom = 1.0f;
  bool force = false;
  bool panel = true;                 // the spectrum panel beside the bed (needs series.h5)
  double diameter = 200e-6;          // m, for the Hz and N/m of the panel and the soundtrack's pitch
  bool audio = false;                // a soundtrack: the bed's vz at the physical scale, in sync (AAC)
};

int renderRun(const RenderOptions& options);

}  // namespace booming::app

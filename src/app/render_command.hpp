#pragma once
// booming render: an MP4 video of the bed (OSMesa + libav), either of a finished run's trajectory.h5 or of a
// scene simulated for the purpose, in a pipeline: the engine runs on the main thread while a render thread
// draws each frame as it comes and the encoder's thread compresses it, so a video costs little more than
// its simulation.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace booming::app {

struct RenderOptions {
  std::string source;                // a run folder with trajectory.h5, or a scene (name or TOML file)
  std::vector<std::string> overrides;  // --set for a scene
  std::filesystem::path runDir;      // where a scene's run goes (default recordings/<scene.name>/)
  std::filesystem::path output;      // default <run folder>/video.mp4
  std::string camera = "side";
  std::string colour = "vz";
  std::string size = "1280x720";
  int fps = 30;
  std::optional<double> range;       // colour range (sqrt(gd) or d); default an envelope of the 80th percentile
  double modeBand = 0.3;             // mode filter: bandwidth relative to the mode frequency
  float orbit = 0.0f;                // degrees
  float zoom = 1.0f;
  bool force = false;
  bool panel = true;                 // the spectrum panel beside the bed (needs series.h5)
  double diameter = 200e-6;          // m, for the Hz and N/m of the panel and the soundtrack's pitch
  bool audio = false;                // a soundtrack: the bed's vz at the physical scale, in sync (AAC)
  int threads = 0;                   // engine threads for a scene (0: the scene's)
};

// Renders options.source (a folder or a scene, see above).
int renderCommand(const RenderOptions& options);

}  // namespace booming::app

#pragma once
// A finished run's folder as a video's source: what the folder tells the video beside its frames (the series
// for the panel, the mode's frequency and the sound; the run's facts), and the grains' colour values frame by
// frame with each frame's colour range (an envelope that follows the bed's agitation, or the mode filter).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/h5md.hpp"
#include "render/colormap.hpp"
#include "ui/live_view.hpp"

namespace booming::ui {

// The series, the run's facts and the mode frequency (analysis.json, else the running spectrum's peak of the
// whole series, else the chain model of summary.json).
struct FolderFacts {
  bool haveSeries = false;
  Series series;
  RunFacts facts;
  double kn = 0.0;
  std::optional<double> modeFrequency;
};
FolderFacts readFolderFacts(const std::filesystem::path& dir);

struct ColouringOptions {
  render::ColourMode mode = render::ColourMode::VerticalVelocity;
  std::optional<double> range;  // a fixed colour range (sqrt(gd) or d); none: the envelope
  double modeBand = 0.3;        // the mode filter's bandwidth relative to the mode frequency
};

// The grains' colour values frame by frame, and the colour range of each frame.
class FolderColouring {
 public:
  FolderColouring(const io::TrajectoryReader& trajectory, const ColouringOptions& o, const FolderFacts& folder,
                  double frameDt);
  // Loads frame k: positions() and values() hold it.
  void load(std::size_t k);
  // The colour range of frame k (see envelope()).
  double range(std::size_t k) const;
  const std::vector<float>& positions() const { return m_x; }
  const std::vector<float>& values() const { return m_values; }
  const std::vector<std::uint8_t>& fixed() const { return m_fixed; }
  double top() const { return m_top; }  // the bed's highest grain top in the first frame, d
  const std::vector<double>& centres() const { return m_centres; }  // the mode filter's, per frame
  // How the range and the values are made, in words (the video's sidecar).
  std::string rangeRule() const;

 private:
  void filterMode(const FolderFacts& folder, double frameDt);
  void envelope(const std::optional<double>& modeFrequency, double frameDt);
  // Frame k's positions and velocities into m_x and m_v: from the trajectory the first time, then from memory
  // when every frame fits in kCacheBytes (the mode filter, the envelope and the drawing each visit every frame:
  // one read of the file instead of up to three).
  void readFrame(std::size_t k);
  static constexpr std::size_t kCacheBytes = std::size_t{1} << 30;

  const io::TrajectoryReader& m_trajectory;
  ColouringOptions m_options;
  render::ColourMode m_mode;
  std::size_t m_n;
  std::vector<std::uint8_t> m_fixed;
  std::vector<float> m_x, m_v, m_values, m_filtered;
  std::vector<float> m_cache;          // every frame's positions then velocities (6 floats per grain), or empty
  std::vector<std::uint8_t> m_cached;  // per frame: in m_cache
  std::vector<double> m_centres, m_percentile;
  double m_top = 1.0;
  std::ptrdiff_t m_window = 0;
  double m_rangePercentile = kPercentile;
};

}  // namespace booming::ui

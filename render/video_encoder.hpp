#pragma once
// H.264 (libx264, yuv420p) in MP4 with the index at the front (movflags +faststart): plays in browsers
// and common players. RGBA frames in, written under a temporary name and renamed by finish(), so a
// failed or killed render never leaves a half video under the final name.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace booming::render {

struct EncodeError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct VideoSettings {
  int width = 1280;   // even
  int height = 720;   // even
  int fps = 30;
  int crf = 20;       // x264 quality (lower: better, larger)
  std::string preset = "veryfast";
  // A mono 48 kHz soundtrack muxed as AAC in sync with the frames (sample k plays at k / 48000 s), or none.
  const std::vector<float>* audio = nullptr;
};

class VideoEncoder {
 public:
  VideoEncoder(const std::filesystem::path& path, const VideoSettings& settings);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // One frame: width x height RGBA pixels, rows from the top down.
  void addFrame(const std::uint8_t* rgba);
  // Flushes the encoder, writes the index and renames the file into place.
  void finish();
  std::int64_t frames() const { return m_frames; }

 private:
  struct State;
  std::unique_ptr<State> m_state;
  std::filesystem::path m_path;
  std::filesystem::path m_temporary;
  std::int64_t m_frames = 0;
  bool m_finished = false;
};

// Decodes a video file (for tests and checks): its frame count, size, duration and, optionally, every
// frame as RGBA (rows from the top down).
struct DecodedVideo {
  int width = 0;
  int height = 0;
  double fps = 0.0;
  std::int64_t frames = 0;
  int videoStreams = 0;
  int audioStreams = 0;
  std::vector<std::vector<std::uint8_t>> rgba;  // filled when asked for
};
DecodedVideo decodeVideo(const std::filesystem::path& path, bool keepFrames);

}  // namespace booming::render

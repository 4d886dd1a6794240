#pragma once
// H.264 (libx264, yuv420p) in MP4 with the index at the front (movflags +faststart): plays in browsers
// and common players. RGBA frames in, written under a temporary name and renamed by finish(), so a
// failed or killed render never leaves a half video under the final name. Frames are converted and encoded
// on a thread of the encoder's own (a queue of two frames), so that the caller draws the next frame meanwhile.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace booming::render {

struct EncodeError : std::runtime_error {
  // `systemError`: the errno when the operating system refused (no space, no permission, ...), else 0.
  explicit EncodeError(const std::string& message, int error = 0) : std::runtime_error(message), systemError(error) {}
  int systemError = 0;
};

struct VideoSettings {
  int width = 1280;   // even
  int height = 720;   // even
  int fps = 30;
  int crf = 20;       // x264 quality (lower: better, larger)
  std::string preset = "veryfast";
  // A mono 48 kHz soundtrack muxed as AAC in sync with the frames (sample k plays at k / 48000 s), or none.
  const std::vector<float>* audio = nullptr;
  // An AAC track whose samples come only with finish(), for a pipeline that knows its sound at the end
  // (the muxer then holds the video packets back until the audio comes, so the streams stay interleaved).
  bool lateAudio = false;
};

class VideoEncoder {
 public:
  VideoEncoder(const std::filesystem::path& path, const VideoSettings& settings);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // One frame: width x height RGBA pixels, rows from the top down (copied: the caller may reuse them).
  // Rethrows an error of the encoding thread.
  void addFrame(const std::uint8_t* rgba);
  // Flushes the encoder, writes the index and renames the file into place. With settings.lateAudio, the
  // soundtrack (mono 48 kHz) is given here.
  void finish(const std::vector<float>* lateAudio = nullptr);
  std::int64_t frames() const { return m_frames; }

 private:
  struct State;
  struct Worker;
  void stopWorker();
  std::unique_ptr<State> m_state;
  std::unique_ptr<Worker> m_worker;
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

#pragma once
// JPEG frames in memory (libavcodec's MJPEG encoder, full-range YUV 4:2:0 through libswscale): what the
// explorer streams to a browser. One encoder per frame size, reused frame after frame.
#include <cstdint>
#include <memory>
#include <vector>

namespace booming::render {

class JpegEncoder {
 public:
  // quality 2 (best) .. 31 (smallest), libavcodec's qscale. Throws EncodeError naming what failed.
  JpegEncoder(int width, int height, int quality = 5);
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;
  // width x height RGBA pixels, rows from the top down, into the bytes of one JPEG file.
  void encode(const std::uint8_t* rgba, std::vector<std::uint8_t>& jpeg);

 private:
  struct State;
  std::unique_ptr<State> m_state;
};

}  // namespace booming::render

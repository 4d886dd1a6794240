#pragma once
// The explorer in a browser (a backend, backend.hpp): each frame JPEG-encoded (libavcodec) while a page
// watches and published by the FrameServer, with the state and the last sound; the page's input reaches the
// explorer through the server's RemoteInput.
#include <memory>
#include <string>
#include <vector>

#include "render/jpeg.hpp"
#include "ui/explore/backend.hpp"
#include "ui/explore/frame_server.hpp"

namespace booming::ui::explore {

class Browser final : public Backend {
 public:
  Browser(FrameServer& server, int width, int height) : m_server(server), m_jpeg(width, height) {}
  bool pump(Explorer&) override { return true; }  // the server's threads queue the input as it comes
  void present(const std::vector<std::uint8_t>& rgba) override;
  void publishState(const std::string& state) override { m_server.publishState(state); }
  void offerSound(const std::vector<std::uint8_t>& wav) override { m_server.publishSound(wav); }

 private:
  FrameServer& m_server;
  render::JpegEncoder m_jpeg;
  std::vector<std::uint8_t> m_encoded;
};

}  // namespace booming::ui::explore

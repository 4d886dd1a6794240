#pragma once
// The explorer's window/input interface: where its frames go and where its input comes from. The SDL window,
// the browser server, the script player and the tests' mock are backends; the frame loop (frame_loop.hpp)
// drives them all alike, frame by frame: pump, newFrame (inside the explorer's frame), present.
#include <cstdint>
#include <string>
#include <vector>

namespace booming::ui::explore {

class Explorer;

class Backend {
 public:
  virtual ~Backend() = default;
  // Before a frame: hands the input that arrived to the explorer (explorer.input(), or ImGui's own platform
  // backend); false when the person closed it, which ends the loop.
  virtual bool pump(Explorer& explorer) = 0;
  // Just before Dear ImGui's new frame: a platform backend's own NewFrame (the SDL window's); most have none.
  virtual void newFrame() {}
  // The frame drawn: RGBA rows, top row first, the explorer's size.
  virtual void present(const std::vector<std::uint8_t>& rgba) = 0;
  // The explorer's state as JSON, 4 times a second (of wall time).
  virtual void publishState(const std::string& /*json*/) {}
  // A sound asked for (listen): played (true), or false and why not.
  virtual bool play(const std::vector<float>& /*samples*/, std::string& /*why*/) { return false; }
  // The same sound as the bytes of a WAV file, for a backend that offers it.
  virtual void offerSound(const std::vector<std::uint8_t>& /*wav*/) {}
};

}  // namespace booming::ui::explore

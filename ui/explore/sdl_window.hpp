#pragma once
// The explorer in an SDL2 window (a backend, backend.hpp): the frames copied into the window's software
// surface, its mouse and keyboard handed to Dear ImGui's SDL backend (compiled from the source Debian ships),
// its sounds played by SDL's audio.
#include <SDL.h>

#include <string>
#include <vector>

#include "ui/explore/backend.hpp"

namespace booming::ui::explore {

class SdlWindow final : public Backend {
 public:
  SdlWindow(int width, int height, const std::string& title);
  // The window itself, once there is something to show (the bed may take a while to prepare).
  void open();
  ~SdlWindow() override;
  // After the ImGui context exists: its SDL backend takes the window's events. Detach before the context goes.
  void attachImGui();
  void detachImGui();
  // Hands the window's events to ImGui (and its presses to the explorer); false when the window was closed.
  // A key pressed and released between two frames would never be seen down by ImGui (its SDL backend keeps
  // short mouse clicks, not short key taps): such a release is held back to the next frame.
  bool pump(Explorer& explorer) override;
  void newFrame() override;
  void present(const std::vector<std::uint8_t>& rgba) override;
  bool play(const std::vector<float>& samples, std::string& why) override;

 private:
  int m_width, m_height;
  std::string m_title;
  SDL_Window* m_window = nullptr;
  SDL_AudioDeviceID m_audio = 0;
  bool m_imgui = false;
  std::vector<SDL_Event> m_deferred;
};

}  // namespace booming::ui::explore

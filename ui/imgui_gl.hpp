#pragma once
// Dear ImGui (Debian's 1.86) on the current OSMesa context: the OpenGL3 backend is compiled from the source
// Debian ships (its prebuilt loader opens libGL, which OSMesa does not need), with GL prototypes from
// libOSMesa. One ImGuiLayer per context; frames are drawn into the current framebuffer.

#include <functional>

namespace booming::ui {

class ImGuiLayer {
 public:
  // Creates the ImGui context, the font atlas (the built-in font at `fontPixels`) and the GL objects.
  ImGuiLayer(int width, int height, float fontPixels = 18.0f);
  ~ImGuiLayer();
  ImGuiLayer(const ImGuiLayer&) = delete;
  ImGuiLayer& operator=(const ImGuiLayer&) = delete;

  // Runs one ImGui frame: `build` issues ImGui calls (windows, draw lists), then it is rendered over what
  // the framebuffer holds. `feed`, when given, runs just before ImGui's new frame: the place to hand it the
  // frame's input (a platform backend's NewFrame, or events from elsewhere). The display size stays the
  // framebuffer's whatever `feed` sets.
  void frame(const std::function<void()>& build, float deltaSeconds = 1.0f / 30.0f,
             const std::function<void()>& feed = {});

 private:
  int m_width;
  int m_height;
};

}  // namespace booming::ui

#include "imgui_gl.hpp"

#include <imgui.h>

#include "backends/imgui_impl_opengl3.h"
#include "render/gl_context.hpp"

namespace booming::ui {

ImGuiLayer::ImGuiLayer(int width, int height, float fontPixels) : m_width(width), m_height(height) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // headless: no imgui.ini
  io.LogFilename = nullptr;
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  ImFontConfig font;
  font.SizePixels = fontPixels;
  io.Fonts->AddFontDefault(&font);
  ImGui::StyleColorsDark();
  if (!ImGui_ImplOpenGL3_Init("#version 410 core")) {
    ImGui::DestroyContext();
    throw render::RenderError("Dear ImGui: initialising the OpenGL3 backend failed");
  }
}

ImGuiLayer::~ImGuiLayer() {
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext();
}

void ImGuiLayer::frame(const std::function<void()>& build, float deltaSeconds, const std::function<void()>& feed) {
  ImGuiIO& io = ImGui::GetIO();
  ImGui_ImplOpenGL3_NewFrame();
  if (feed) feed();
  io.DisplaySize = ImVec2(static_cast<float>(m_width), static_cast<float>(m_height));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  io.DeltaTime = deltaSeconds > 0.0f ? deltaSeconds : 1.0f / 30.0f;
  ImGui::NewFrame();
  build();
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  render::checkGl("drawing the ImGui layer");
}

}  // namespace booming::ui

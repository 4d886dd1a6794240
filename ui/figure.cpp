#include "figure.hpp"

#include <vector>

#include "imgui_gl.hpp"
#include "palette.hpp"
#include "render/gl_context.hpp"
#include "render/png.hpp"

namespace booming::ui {

void writeFigure(const std::filesystem::path& path, int width, int height, const std::function<void(ImVec2)>& draw,
                 float fontPixels) {
  render::OffscreenContext context(width, height);
  std::vector<std::uint8_t> pixels;
  {
    ImGuiLayer layer(width, height, fontPixels);
    layer.frame([&] {
      ImGui::GetForegroundDrawList()->AddRectFilled(ImVec2(0, 0), ImVec2(static_cast<float>(width), static_cast<float>(height)),
                                                    palette::kBackground);
      draw(ImVec2(static_cast<float>(width), static_cast<float>(height)));
    });
    context.readPixels(pixels);
  }
  render::writePng(path, pixels, width, height);
}

}  // namespace booming::ui

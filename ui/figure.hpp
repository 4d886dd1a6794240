#pragma once
// A figure drawn offscreen with Dear ImGui (plots of plot.hpp on a light or dark page) and written as PNG:
// the analysis' plots and the reports' pictures. Needs no current context: it makes its own.

#include <imgui.h>

#include <filesystem>
#include <functional>

namespace booming::ui {

// Calls `draw(size)` inside one ImGui frame of a width x height page (draw on ImGui::GetForegroundDrawList()),
// then writes the pixels to `path`.
void writeFigure(const std::filesystem::path& path, int width, int height, const std::function<void(ImVec2)>& draw,
                 float fontPixels = 16.0f);

}  // namespace booming::ui

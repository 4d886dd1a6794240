// The explorer's Dear ImGui interface: the controls' window, the caption, the mouse over the view and the
// key shortcuts, each calling the same setters as a script does.
#include <SDL_scancode.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>

#include "ui/explore/explorer.hpp"

namespace booming::ui::explore {

void Explorer::remember(const std::string& name, double min, double max, bool logarithmic) {
  // The item's frame (a slider's rectangle includes its label, to the right of the frame).
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  const float frame = min < max ? std::min(b.x - a.x, ImGui::CalcItemWidth()) : b.x - a.x;
  m_widgets[name] = Widget{a.x, a.y, a.x + frame, b.y, min, max, logarithmic};
}

// The mouse over the 3D view (not over a window): left drag orbits, right drag pans, the wheel zooms.
void Explorer::handleView() {
  ImGuiIO& io = ImGui::GetIO();
  const bool inView = io.MousePos.x >= static_cast<float>(m_composer->panelWidth()) && io.MousePos.x < m_width &&
                      io.MousePos.y >= 0.0f && io.MousePos.y < m_height;
  if (!io.WantCaptureMouse && inView) {
    for (int b = 0; b < 2; ++b) {
      // The press starts a drag. Its frame's motion counts from where the button went down: a window reports
      // that place (notePress); remote input presses where its pointer already is.
      if (ImGui::IsMouseClicked(b)) {
        m_drag = b;
        if (m_pressAt) {
          applyDrag(ImVec2(io.MousePos.x - m_pressAt->x, io.MousePos.y - m_pressAt->y));
          m_pressAt.reset();
        }
        return;
      }
    }
    if (io.MouseWheel != 0.0f) m_camera.zoom = std::clamp(m_camera.zoom * std::pow(1.15f, io.MouseWheel), 0.2f, 8.0f);
  }
  if (m_drag >= 0 && io.MousePos.x > -1e20f && io.MousePosPrev.x > -1e20f) applyDrag(io.MouseDelta);
  if (m_drag >= 0 && !io.MouseDown[m_drag]) m_drag = -1;  // after the motion up to the release
}

// Left drag orbits (0.4 degrees per pixel) and raises the camera (0.3 per pixel); right drag pans.
void Explorer::applyDrag(ImVec2 d) {
  if (m_drag == 0) {
    m_camera.orbit += 0.4f * d.x;
    m_camera.elevation = std::clamp(m_camera.elevation + 0.3f * d.y, -80.0f, 80.0f);
  } else if (m_drag == 1) {
    m_camera.panX -= d.x / static_cast<float>(m_composer->viewWidth()) / m_camera.zoom;
    m_camera.panY += d.y / static_cast<float>(m_height) / m_camera.zoom;
  }
}

void Explorer::handleKeys() {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput) return;
  struct Key {
    int code;
    const char* name;
  };
  static const Key keys[] = {{SDL_SCANCODE_SPACE, "space"}, {SDL_SCANCODE_N, "n"},      {SDL_SCANCODE_1, "1"},
                             {SDL_SCANCODE_2, "2"},         {SDL_SCANCODE_3, "3"},      {SDL_SCANCODE_C, "c"},
                             {SDL_SCANCODE_P, "p"},         {SDL_SCANCODE_H, "h"},      {SDL_SCANCODE_R, "r"},
                             {SDL_SCANCODE_S, "s"},         {SDL_SCANCODE_L, "l"},      {SDL_SCANCODE_Q, "q"},
                             {SDL_SCANCODE_ESCAPE, "escape"}, {SDL_SCANCODE_LEFT, "left"}, {SDL_SCANCODE_RIGHT, "right"}};
  for (const Key& k : keys) {
    if (!ImGui::IsKeyPressed(k.code, false)) continue;
    m_lastKey = k.name;
    switch (k.code) {
      case SDL_SCANCODE_SPACE: setPlaying(!m_playing); break;
      case SDL_SCANCODE_N: step(1); break;
      case SDL_SCANCODE_1: setPreset(0); break;
      case SDL_SCANCODE_2: setPreset(1); break;
      case SDL_SCANCODE_3: setPreset(2); break;
      case SDL_SCANCODE_C: setColour((m_colour + 1) % 6); break;
      case SDL_SCANCODE_P: setPanel(!m_panel); break;
      case SDL_SCANCODE_H: setControls(!m_showControls); break;
      case SDL_SCANCODE_R: toggleRecording(); break;
      case SDL_SCANCODE_S: requestScreenshot(); break;
      case SDL_SCANCODE_L: listen(); break;
      case SDL_SCANCODE_LEFT: setTheta(m_theta - 0.5); break;
      case SDL_SCANCODE_RIGHT: setTheta(m_theta + 0.5); break;
      default: m_quit = true; break;
    }
  }
}

// The record behind the running spectrum: the bed's mean vz over its window, the cursor (red) at the time
// of the frame shown.
void Explorer::drawRecordStrip(float width) {
  const std::size_t n = m_series.vz.size();
  if (n < 2) return;
  const std::size_t stride = std::max<std::size_t>(1, n / 240);
  m_strip.clear();
  for (std::size_t i = 0; i < n; i += stride) m_strip.push_back(static_cast<float>(m_series.vz[i]));
  const auto [lo, hi] = std::minmax_element(m_strip.begin(), m_strip.end());
  const float pad = 0.05f * std::max(*hi - *lo, 1e-6f);
  ImGui::PlotLines("##record", m_strip.data(), static_cast<int>(m_strip.size()), 0, nullptr, *lo - pad, *hi + pad,
                   ImVec2(width - 16.0f, 40.0f));
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  const double t0 = m_series.time.front(), t1 = m_series.time.back();
  const float u = t1 > t0 ? static_cast<float>(std::clamp((m_snap.time - t0) / (t1 - t0), 0.0, 1.0)) : 1.0f;
  const float x = a.x + u * (b.x - a.x);
  ImGui::GetWindowDrawList()->AddLine(ImVec2(x, a.y), ImVec2(x, b.y), IM_COL32(230, 60, 60, 255), 2.0f);
  m_widgets["record_strip"] = Widget{a.x, a.y, b.x, b.y, t0, t1, false};
  ImGui::TextDisabled("vz_bed %.1f..%.1f (spectrum record)", t0, t1);
}

// The controls' column: at most 270 pixels, at most 45% of what the spectrum panel leaves.
float Explorer::controlsWidth() const {
  return std::min(270.0f, 0.45f * static_cast<float>(m_width - m_composer->panelWidth()));
}

void Explorer::buildInterface() {
  handleView();
  handleKeys();
  const float viewLeft = static_cast<float>(m_composer->panelWidth());
  if (!m_caption.empty()) {
    ImDrawList* draw = ImGui::GetForegroundDrawList();
    const ImVec2 size = ImGui::CalcTextSize(m_caption.c_str());
    const ImVec2 at(viewLeft + 0.5f * (static_cast<float>(m_width) - viewLeft - size.x), static_cast<float>(m_height) - size.y - 14.0f);
    draw->AddRectFilled(ImVec2(at.x - 8, at.y - 5), ImVec2(at.x + size.x + 8, at.y + size.y + 5), IM_COL32(0, 0, 0, 170), 4.0f);
    draw->AddText(at, IM_COL32(255, 255, 255, 255), m_caption.c_str());
  }
  if (!m_showControls) return;
  const float width = controlsWidth();
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(m_width) - 6.0f, 6.0f), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
  ImGui::SetNextWindowSize(ImVec2(width, 0.0f), ImGuiCond_Always);
  // Never taller than the frame: a small frame scrolls the controls instead of hiding them.
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0.0f), ImVec2(width, static_cast<float>(m_height) - 12.0f));
  ImGui::SetNextWindowBgAlpha(0.78f);
  ImGui::Begin("booming explore", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoSavedSettings);
  ImGui::PushItemWidth(width * 0.55f);
  ImGui::Text("t %.2f sqrt(d/g)  %.0f fps  %.2f sqrt(d/g)/s", m_snap.time, fpsMean(), m_snap.rate);
  if (ImGui::Button(m_playing ? "pause" : "play")) setPlaying(!m_playing);
  remember("play", 0, 0, false);
  ImGui::SameLine();
  if (ImGui::Button("step")) step(1);
  remember("step", 0, 0, false);
  ImGui::SameLine();
  if (ImGui::Button(m_encoder ? "stop" : "record")) toggleRecording();
  remember("record", 0, 0, false);
  ImGui::SameLine();
  if (ImGui::Button("shot")) requestScreenshot();
  remember("screenshot", 0, 0, false);
  ImGui::SameLine();
  if (ImGui::Button("listen")) listen();
  remember("listen", 0, 0, false);
  if (ImGui::SliderFloat("speed", &m_speed, 0.0f, 5.0f, m_speed <= 0.0f ? "fastest" : "%.2f /s")) setSpeed(m_speed);
  remember("speed", 0, 5, false);
  if (ImGui::SliderFloat("theta deg", &m_theta, 0.0f, 45.0f, "%.2f")) setTheta(m_theta);
  remember("theta", 0, 45, false);
  if (ImGui::SliderFloat("kn mg/d", &m_kn, 2e3f, 2e7f, "%.3g", ImGuiSliderFlags_Logarithmic)) setKn(m_kn);
  remember("kn", 2e3, 2e7, true);
  if (std::abs(m_snap.kn - m_snap.targetKn) > 1e-6 * m_snap.targetKn) {
    ImGui::Text("  ramping: kn %.3g, dt %.2e", m_snap.kn, m_snap.dt);
  }
  float um = static_cast<float>(m_diameter * 1e6);
  if (ImGui::SliderFloat("d um", &um, 20.0f, 2000.0f, "%.0f", ImGuiSliderFlags_Logarithmic)) setDiameter(um * 1e-6);
  remember("diameter", 20, 2000, true);
  int colour = m_colour;
  if (ImGui::Combo("colour", &colour, kColourNames, 6)) setColour(colour);
  remember("colour", 0, 5, false);
  ImGui::Checkbox("auto range", &m_autoRange);
  if (!m_autoRange) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(width * 0.3f);
    ImGui::SliderFloat("##range", &m_range, 0.001f, 2.0f, "%.3f", ImGuiSliderFlags_Logarithmic);
  }
  for (int p = 0; p < 3; ++p) {
    if (p) ImGui::SameLine();
    if (ImGui::Button(kPresetNames[p])) setPreset(p);
    remember(kPresetNames[p], 0, 0, false);
  }
  ImGui::SameLine();
  bool panel = m_panel;
  if (ImGui::Checkbox("spectrum", &panel)) setPanel(panel);
  remember("spectrum", 0, 0, false);
  const double hz = std::sqrt(kGravity / m_diameter);
  if (m_spectra.peakVz > 0.0) {
    ImGui::Text("mode %.2f = %.0f Hz, chain %.1f", m_spectra.peakVz, m_spectra.peakVz * hz, m_chain);
  } else {
    ImGui::Text("mode: collecting, chain %.1f", m_chain);
  }
  drawRecordStrip(width);
  if (!m_message.empty()) ImGui::TextWrapped("%s", m_message.c_str());
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("drag: orbit, right-drag: pan, wheel: zoom; keys: space play, n step, 1 2 3 views, c colour, "
                     "p spectrum, h controls, r record, s shot, l listen, arrows theta, q quit");
  ImGui::PopStyleColor();
  ImGui::PopItemWidth();
  ImGui::End();
}

}  // namespace booming::ui::explore

#pragma once
// The video's side panel: the running spectra (up to the current frame) of the bed's mean vertical
// velocity and of its kinetic energy, the detected peak and the chain model's sqrt(kn)/(4 nL) marked,
// frequencies in sqrt(g/d) with the Hz of a chosen grain diameter beside them, and an overlay of the run's
// parameters. Drawn with Dear ImGui into the current frame (inside an ImGuiLayer::frame).

#include <imgui.h>

#include <string>
#include <vector>

namespace booming::ui {

struct SpectrumPanelData {
  std::vector<double> frequency;  // sqrt(g/d)
  std::vector<double> powerVz;    // PSD of vz_bed, (sqrt(gd))^2 per sqrt(g/d)
  std::vector<double> powerKe;    // PSD of the KE per grain (frequencies shared)
  double peakVz = 0.0;            // detected peaks, sqrt(g/d) (0: none yet)
  double peakKe = 0.0;
  double chain = 0.0;             // sqrt(kn) / (4 nL)
  double maxFrequency = 20.0;     // x range of the plots
  double hertzPerUnit = 0.0;      // sqrt(g/d) in Hz for the chosen d
  double diameter = 200e-6;       // m
  std::vector<std::string> overlay;  // lines of text: time, theta, kn, N, ...
  double colourRange = 0.0;       // the colour bar: -range blue, 0 white, +range red (0: no bar)
  std::string colourLabel;        // e.g. "vz, sqrt(gd)"
};

void drawSpectrumPanel(ImVec2 topLeft, ImVec2 size, const SpectrumPanelData& data);

}  // namespace booming::ui

#pragma once
// The figures' colours, named once by what they show, so that a colour means the same thing in every PNG plot,
// in the video's spectrum panel and in the explorer: blue the vertical velocity (and measured points), orange
// the kinetic energy, red a peak (and the tone), green a model or a guide (the chain model, a fit, the paper's
// law), on the plots' dark background.

#include <imgui.h>

namespace booming::ui::palette {

inline constexpr ImU32 kVz = IM_COL32(120, 190, 255, 255);       // vz, points measured, flows that stop
inline constexpr ImU32 kKe = IM_COL32(255, 190, 90, 255);        // kinetic energy, a first measured series
inline constexpr ImU32 kPeak = IM_COL32(255, 90, 90, 255);       // a spectral peak, the tone of a sound
inline constexpr ImU32 kFlows = IM_COL32(255, 110, 110, 255);    // flows that go on
inline constexpr ImU32 kBand = IM_COL32(255, 170, 170, 255);     // the band around a peak or tone
inline constexpr ImU32 kModel = IM_COL32(160, 230, 140, 255);    // a model, a fit's law, a guide
inline constexpr ImU32 kRunning = IM_COL32(255, 220, 120, 255);  // still running
inline constexpr ImU32 kSeries[3] = {kKe, IM_COL32(200, 140, 255, 255), IM_COL32(120, 220, 220, 255)};
inline constexpr ImU32 kText = IM_COL32(235, 235, 235, 255);
inline constexpr ImU32 kGrey = IM_COL32(170, 170, 170, 255);       // secondary text and marks
inline constexpr ImU32 kUndecided = IM_COL32(190, 190, 190, 255);  // neither stopped nor steady
inline constexpr ImU32 kBackground = IM_COL32(16, 17, 20, 255);    // behind a figure's panels

}  // namespace booming::ui::palette

#include "analysis/figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "analysis/hertz.hpp"
#include "render/colormap.hpp"
#include "ui/figure.hpp"
#include "ui/palette.hpp"
#include "ui/plot.hpp"

namespace booming::analysis {

namespace fs = std::filesystem;

namespace {


ui::Axis fitted(const std::vector<double>& v, std::size_t from, std::size_t to, const std::string& label) {
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = from; i < to && i < v.size(); ++i) {
    lo = std::min(lo, v[i]);
    hi = std::max(hi, v[i]);
  }
  if (!(hi > lo)) hi = lo + 1.0;
  const double pad = 0.05 * (hi - lo);
  return ui::Axis{lo - pad, hi + pad, false, label};
}

ui::Axis powerAxis(const std::vector<double>& f, const std::vector<double>& p, double fmax, const std::string& label) {
  double hi = 0.0;
  for (std::size_t k = 1; k < f.size(); ++k) {
    if (f[k] <= fmax) hi = std::max(hi, p[k]);
  }
  if (!(hi > 0.0)) hi = 1.0;
  const double top = std::pow(10.0, std::ceil(std::log10(hi)));
  return ui::Axis{top * 1e-7, top, true, label};
}

// Kinetic energy against time, with an inset of 4 periods at the peak's largest swing.
void kineticEnergyFigure(const fs::path& path, const BedModeReport& r) {
  ui::writeFigure(path, 960, 540, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    ui::Plot plot(list, ImVec2(10, 10), ImVec2(size.x - 20, size.y - 20),
                  ui::Axis{r.time.front(), r.time.back(), false, "time, sqrt(d/g)"},
                  fitted(r.ke, 0, r.ke.size(), ""), "kinetic energy per mobile grain (translational), m g d");
    plot.line(r.time, r.ke, ui::palette::kKe, 1.5f);
    // The inset: the 4 periods after the sample where |vz_bed| peaks.
    const auto peak = static_cast<std::size_t>(
        std::max_element(r.vz.begin(), r.vz.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }) - r.vz.begin());
    const double span = 4.0 / std::max(r.refinedFrequency, 1e-6);
    std::size_t to = peak;
    while (to < r.time.size() && r.time[to] < r.time[peak] + span) ++to;
    const std::size_t from = peak;
    if (to > from + 8) {
      const ImVec2 at(size.x * 0.45f, size.y * 0.12f), inset(size.x * 0.5f, size.y * 0.45f);
      list->AddRectFilled(at, ImVec2(at.x + inset.x, at.y + inset.y), ui::palette::kBackground);
      const std::vector<double> t(r.time.begin() + static_cast<std::ptrdiff_t>(from), r.time.begin() + static_cast<std::ptrdiff_t>(to));
      const std::vector<double> e(r.ke.begin() + static_cast<std::ptrdiff_t>(from), r.ke.begin() + static_cast<std::ptrdiff_t>(to));
      ui::Plot zoom(list, at, inset, ui::Axis{t.front(), t.back(), false, ""}, fitted(e, 0, e.size(), ""),
                    fmt::format("zoom: 4 periods of f_v = {:.3f} from t = {:.2f}", r.refinedFrequency, t.front()));
      zoom.line(t, e, ui::palette::kKe, 2.0f);
    }
  });
}

// Spectra of vz_bed and of the kinetic energy, peak and chain model marked, up to fmax.
void spectraFigure(const fs::path& path, const BedModeReport& r, double fmax) {
  ui::writeFigure(path, 960, 720, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    const float h = 0.5f * (size.y - 30);
    ui::Plot a(list, ImVec2(10, 10), ImVec2(size.x - 20, h), ui::Axis{0.0, fmax, false, "frequency, sqrt(g/d)"},
               powerAxis(r.vzSpectrum.frequency, r.vzSpectrum.power, fmax, ""),
               fmt::format("PSD of the bed's mean vz: peak {:.3f} +- {:.3f}, {:.0f} x background, amplitude {:.3g} sqrt(gd)",
                           r.refinedFrequency, r.frequencyUncertainty, r.peakRatio, r.amplitude));
    a.line(r.vzSpectrum.frequency, r.vzSpectrum.power, ui::palette::kVz);
    a.marker(r.refinedFrequency, ui::palette::kPeak, fmt::format("f_v {:.3f}", r.refinedFrequency), false, 0.0f);
    a.marker(r.chainFrequency, ui::palette::kModel, fmt::format("chain sqrt(kn)/(4 nL) = {:.3f}", r.chainFrequency), true, 1.1f);
    ui::Plot b(list, ImVec2(10, 20 + h), ImVec2(size.x - 20, h), ui::Axis{0.0, fmax, false, "frequency, sqrt(g/d)"},
               powerAxis(r.keSpectrum.frequency, r.keSpectrum.power, fmax, ""),
               fmt::format("PSD of the kinetic energy: peak {:.3f} +- {:.3f} = {:.2f} f_v (2 for a harmonic vibration about rest)",
                           r.keFrequency, r.keFrequencyUncertainty, r.keOverVz));
    b.line(r.keSpectrum.frequency, r.keSpectrum.power, ui::palette::kKe);
    b.marker(r.keFrequency, ui::palette::kPeak, fmt::format("f_KE {:.3f}", r.keFrequency), false, 0.0f);
    b.marker(2.0 * r.refinedFrequency, ui::palette::kText, "2 f_v", true, 1.1f);
    b.marker(r.chainFrequency, ui::palette::kModel, "chain", true, 2.2f);
  });
}

// The spectrogram of vz_bed (log power, 4 decades), its ridge and the chain model: a drifting peak shows.
void spectrogramFigure(const fs::path& path, const BedModeReport& r, double fmax) {
  const Spectrogram& g = r.vzSpectrogram;
  ui::writeFigure(path, 960, 540, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    const double t0 = r.time.front() + g.time.front(), t1 = r.time.front() + g.time.back();
    const double dtColumn = g.columns() > 1 ? (g.time[1] - g.time[0]) : 1.0;
    std::size_t bins = 0;
    while (bins < g.frequency.size() && g.frequency[bins] <= fmax) ++bins;
    double top = 0.0;
    for (std::size_t j = 0; j < g.columns(); ++j) {
      for (std::size_t k = 1; k < bins; ++k) top = std::max(top, g.at(j, k));
    }
    // The colour bar at the right: each cell's power over the record's highest, over 4 decades.
    ui::colourBar(list, ImVec2(size.x - 96, 70), ImVec2(22, size.y - 150), 1e-4, 1.0, true, "power / max", [](double f) {
      const render::Rgba c = render::sequential(f, 1.0);
      return IM_COL32(c[0], c[1], c[2], 255);
    });
    ui::Plot plot(list, ImVec2(10, 10), ImVec2(size.x - 126, size.y - 20),
                  ui::Axis{t0 - 0.5 * dtColumn, t1 + 0.5 * dtColumn, false, "time, sqrt(d/g)"},
                  ui::Axis{0.0, fmax, false, "frequency, sqrt(g/d)"},
                  fmt::format("spectrogram of the bed's mean vz: {} segments of {} samples, every {} (log power, 4 decades)",
                              g.columns(), r.segment, std::max<std::size_t>(1, r.segment / 4)));
    std::vector<double> ridgeT, ridgeF;
    for (std::size_t j = 0; j < g.columns(); ++j) {
      const double t = r.time.front() + g.time[j];
      std::size_t best = 1;
      for (std::size_t k = 1; k < bins; ++k) {
        const double f = g.frequency[k];
        const double p = g.at(j, k);
        const double shade = top > 0.0 && p > 0.0 ? std::clamp(1.0 + 0.25 * std::log10(p / top), 0.0, 1.0) : 0.0;
        const render::Rgba c = render::sequential(shade, 1.0);
        list->AddRectFilled(plot.toScreen(t - 0.5 * dtColumn, f + 0.5 * g.resolution),
                            plot.toScreen(t + 0.5 * dtColumn, f - 0.5 * g.resolution), IM_COL32(c[0], c[1], c[2], 255));
        if (f >= 0.1 * r.chainFrequency && (g.at(j, best) < p || g.frequency[best] < 0.1 * r.chainFrequency)) best = k;
      }
      ridgeT.push_back(t);
      ridgeF.push_back(g.frequency[best]);
    }
    plot.line(ridgeT, ridgeF, ui::palette::kPeak, 2.0f);
    plot.line({t0, t1}, {r.chainFrequency, r.chainFrequency}, ui::palette::kModel, 1.5f);
    plot.legend({{"ridge", ui::palette::kPeak}, {fmt::format("chain {:.3f}", r.chainFrequency), ui::palette::kModel}});
  });
}

// Depth profiles (time-averaged over the window): downslope velocity, solid fraction, granular temperature,
// and where the series has it the stress against the overburden and the bulk friction against tan theta.
void profilesFigure(const fs::path& path, const BedModeReport& r) {
  const bool stress = r.stressBalance.measured;
  ui::writeFigure(path, stress ? 1400 : 960, 540, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    std::vector<double> z, vx, phi, temperature, zz, xz, weight, shearWeight, friction, zFriction;
    const double tanTheta = r.stressBalance.tanTheta();
    for (const auto& l : r.profiles) {
      z.push_back(l.z);
      vx.push_back(l.vx);
      phi.push_back(l.phi);
      temperature.push_back(l.temperature);
      zz.push_back(l.stressZz);
      xz.push_back(-l.stressXz);
      weight.push_back(l.overburden);
      shearWeight.push_back(l.overburden * tanTheta);
      if (l.z > r.baseHeight + 1.0 && l.z < r.surfaceHeight - 1.0 && l.stressZz > 0.0) {
        friction.push_back(-l.stressXz / l.stressZz);
        zFriction.push_back(l.z);
      }
    }
    const int count = stress ? 5 : 3;
    const float w = (size.x - 10.0f * static_cast<float>(count + 1)) / static_cast<float>(count);
    const ui::Axis height{0.0, z.back() + 0.5, false, ""};
    const struct {
      const std::vector<double>* values;
      const char* label;
      const char* title;
      ImU32 colour;
    } panels[] = {{&vx, "vx, sqrt(gd)", "vx", ui::palette::kVz},
                  {&phi, "solid fraction", "solid fraction", ui::palette::kModel},
                  {&temperature, "T, g d", "temperature", ui::palette::kKe}};
    for (int k = 0; k < 3; ++k) {
      ui::Axis x = fitted(*panels[k].values, 0, z.size(), panels[k].label);
      x.min = std::min(x.min, 0.0);
      ui::Plot plot(list, ImVec2(10 + static_cast<float>(k) * (w + 10), 10), ImVec2(w, size.y - 20), x, height,
                    fmt::format("{} against z (d)", panels[k].title));
      plot.line(*panels[k].values, z, panels[k].colour, 2.0f);
      for (std::size_t i = 0; i < z.size(); ++i) list->AddCircleFilled(plot.toScreen((*panels[k].values)[i], z[i]), 3.0f, panels[k].colour);
    }
    if (!stress) return;
    // The stress beside the weight above (cos theta, and sin theta for the shear).
    ui::Axis sx = fitted(weight, 0, z.size(), "m g / d^2");
    sx.min = 0.0;
    ui::Plot sp(list, ImVec2(10 + 3.0f * (w + 10), 10), ImVec2(w, size.y - 20), sx, height, "stress against z (d)");
    sp.line(weight, z, ui::palette::kGrey, 1.5f);
    sp.line(shearWeight, z, ui::palette::kGrey, 1.5f);
    sp.line(zz, z, ui::palette::kModel, 2.0f);
    sp.line(xz, z, ui::palette::kPeak, 2.0f);
    for (std::size_t i = 0; i < z.size(); ++i) {  // the bins (the overburden grows linearly: a straight s_zz)
      list->AddCircleFilled(sp.toScreen(zz[i], z[i]), 3.0f, ui::palette::kModel);
      list->AddCircleFilled(sp.toScreen(xz[i], z[i]), 3.0f, ui::palette::kPeak);
    }
    sp.legend({{"s_zz", ui::palette::kModel}, {"-s_xz", ui::palette::kPeak}, {"weight", ui::palette::kGrey}});
    const auto& b = r.stressBalance;
    ui::Axis fx{std::max(0.0, tanTheta - 0.2), tanTheta + 0.2, false, "-s_xz/s_zz, grey tan"};
    ui::Plot fp(list, ImVec2(10 + 4.0f * (w + 10), 10), ImVec2(w, size.y - 20), fx, height,
                fmt::format("bulk {:.3f}, tan theta {:.3f}", b.friction, tanTheta));
    fp.line({tanTheta, tanTheta}, {0.0, z.back() + 0.5}, ui::palette::kGrey, 1.5f);
    fp.line(friction, zFriction, ui::palette::kPeak, 2.0f);
    for (std::size_t i = 0; i < zFriction.size(); ++i) list->AddCircleFilled(fp.toScreen(friction[i], zFriction[i]), 3.0f, ui::palette::kPeak);
    fp.line({fx.min, fx.max}, {b.from, b.from}, ui::palette::kGrey, 1.0f);  // the bulk's ends
    fp.line({fx.min, fx.max}, {b.to, b.to}, ui::palette::kGrey, 1.0f);
  });
}

// Mode shape: amplitude and phase against height, the quarter wave beside; only for a detected mode (a
// peak that failed the detection gate has no shape to show).
void modeShapeFigure(const fs::path& path, const BedModeReport& r) {
  ui::writeFigure(path, 960, 540, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    std::vector<double> z, amplitude, phase, quarter, zFine, quarterFine;
    for (const auto& l : r.modeShape) {
      z.push_back(l.z);
      amplitude.push_back(l.amplitude);
      phase.push_back(l.phase);
    }
    const double zTop = r.modeShape.empty() ? 1.0 : r.modeShape.back().z;
    const double height = r.surfaceHeight - r.baseHeight;
    const double norm = std::sin(0.5 * std::numbers::pi * std::clamp((zTop - r.baseHeight) / height, 1e-6, 1.0));
    for (double zz = r.baseHeight; zz <= r.surfaceHeight + 1e-9; zz += 0.05) {
      zFine.push_back(zz);
      quarterFine.push_back(std::sin(0.5 * std::numbers::pi * (zz - r.baseHeight) / height) / norm);
    }
    const float w = 0.5f * (size.x - 30);
    // Height on the vertical axis, as in a bed.
    ui::Plot a(list, ImVec2(10, 10), ImVec2(w, size.y - 20), ui::Axis{0.0, 1.15, false, "amplitude relative to the top layer"},
               ui::Axis{0.0, r.surfaceHeight + 0.5, false, ""},
               fmt::format("height z (d) against amplitude at f = {:.3f}", r.refinedFrequency));
    a.line(quarterFine, zFine, ui::palette::kModel, 2.0f);
    for (std::size_t k = 0; k < z.size(); ++k) {
      const ImVec2 p = a.toScreen(amplitude[k], z[k]);
      list->AddCircleFilled(p, 5.0f, ui::palette::kVz);
    }
    a.legend({{"measured (layers)", ui::palette::kVz}, {"sin(pi (z - base) / 2H)", ui::palette::kModel}});
    ui::Plot b(list, ImVec2(20 + w, 10), ImVec2(w, size.y - 20), ui::Axis{-90.0, 90.0, false, "phase against the top layer, degrees"},
               ui::Axis{0.0, r.surfaceHeight + 0.5, false, ""}, fmt::format("phase (0: in phase); amplitude {:.3f} r.m.s. off the quarter wave", r.modeShapeDeviation));
    for (std::size_t k = 0; k < z.size(); ++k) list->AddCircleFilled(b.toScreen(phase[k], z[k]), 5.0f, ui::palette::kVz);
    b.line({0.0, 0.0}, {0.0, r.surfaceHeight + 0.5}, ui::palette::kModel, 1.0f);
  });
}

}  // namespace

std::vector<fs::path> writeReportPlots(const fs::path& dir, const BedModeReport& r) {
  std::vector<fs::path> written;
  written.push_back(dir / "ke_time.png");
  kineticEnergyFigure(written.back(), r);
  written.push_back(dir / "spectra.png");
  const double fmax = std::max(2.5 * r.chainFrequency, 3.0 * r.refinedFrequency);
  spectraFigure(written.back(), r, fmax);
  if (r.vzSpectrogram.columns() >= 2) {
    written.push_back(dir / "spectrogram.png");
    spectrogramFigure(written.back(), r, fmax);
  }
  if (r.profiles.size() >= 2) {
    written.push_back(dir / "profiles.png");
    profilesFigure(written.back(), r);
  }
  // Only a detected mode has a shape to show (a peak that failed the detection gate has none).
  const fs::path shape = dir / "mode_shape.png";
  if (!r.detection.empty() && !r.detected) {
    fs::remove(shape);
    return written;
  }
  modeShapeFigure(shape, r);
  written.push_back(shape);
  return written;
}

// The paper's Fig. 4: kn d/mg from the Hertz law against d, log-log, for nL = 10, 100, 500, 1000 (paper's
// prefactor solid, sphere-sphere dashed by a thinner line), with the simulated range 2e4 - 2e6 shaded.
void writeHertzFigure(const fs::path& path, const Material& material, double diameter) {
  const std::vector<double> depths = {10.0, 100.0, 500.0, 1000.0};
  const ImU32 colours[] = {IM_COL32(120, 190, 255, 255), IM_COL32(140, 230, 140, 255), IM_COL32(255, 190, 90, 255),
                           IM_COL32(255, 110, 110, 255)};
  std::vector<double> d;
  for (double x = 1e-5; x <= 2e-3 * 1.0001; x *= std::pow(10.0, 0.02)) d.push_back(x);
  ui::writeFigure(path, 960, 640, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    ui::Plot plot(list, ImVec2(10, 10), ImVec2(size.x - 20, size.y - 20), ui::Axis{1e-5, 2e-3, true, "grain diameter d, m"},
                  ui::Axis{1e3, 1e10, true, ""},
                  "kn d / mg from the Hertz law (glass; paper's prefactor thick, sphere-sphere thin) against d");
    // The paper's simulations: kn d/mg from 2e4 to 2e6.
    const ImVec2 a = plot.toScreen(1e-5, 2e6), b = plot.toScreen(2e-3, 2e4);
    list->AddRectFilled(a, b, IM_COL32(255, 255, 255, 28));
    list->AddText(ImVec2(a.x + 6, b.y - ImGui::GetFontSize() - 4), IM_COL32(220, 220, 220, 255),
                  "simulated in the paper: 2e4 to 2e6");
    std::vector<std::pair<std::string, ImU32>> legend;
    for (std::size_t k = 0; k < depths.size(); ++k) {
      for (auto contact : {HertzContact::Paper, HertzContact::SphereSphere}) {
        const double kk = hertzK(material, contact);
        std::vector<double> kn;
        for (double x : d) kn.push_back(hertzStiffness(kk, depths[k], x));
        plot.line(d, kn, colours[k], contact == HertzContact::Paper ? 3.0f : 1.2f);
      }
      legend.push_back({fmt::format("nL = {:g}", depths[k]), colours[k]});
    }
    plot.marker(diameter, IM_COL32(230, 230, 230, 255), fmt::format("d = {:g} um", diameter * 1e6), true, 0.0f);
    plot.legend(legend);
  });
}

}  // namespace booming::analysis

#include "study/figures.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "ui/figure.hpp"
#include "ui/palette.hpp"
#include "ui/plot.hpp"

namespace booming::study {

namespace fs = std::filesystem;

namespace {


ImU32 colourOf(const PointStatus& p) {
  if (!p.done()) return ui::palette::kRunning;
  switch (p.state) {
    case FlowState::Stopped: return ui::palette::kVz;
    case FlowState::Steady: return ui::palette::kFlows;
    case FlowState::Undecided:
    case FlowState::Drifted: return ui::palette::kUndecided;
    case FlowState::Running: return ui::palette::kRunning;
  }
  return ui::palette::kRunning;
}

// A decade-aligned log axis around the positive values.
ui::Axis logAxis(const std::vector<double>& v, const std::string& label) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : v) {
    if (x > 0.0 && std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  }
  if (!std::isfinite(lo)) lo = 0.1, hi = 10.0;
  return ui::Axis{std::pow(10.0, std::floor(std::log10(lo * 0.8))), std::pow(10.0, std::ceil(std::log10(hi * 1.25))), true, label};
}

// A curve's label at its end (x, y), kept inside the data area: to the end's left near the right edge (xMax).
void endLabel(ImDrawList* list, const ui::Plot& plot, double x, double y, double xMax, ImU32 colour, const std::string& label) {
  const ImVec2 end = plot.toScreen(x, y);
  const float width = ImGui::CalcTextSize(label.c_str()).x;
  const float right = plot.toScreen(xMax, 1.0).x;
  const float at = end.x + 4 + width <= right ? end.x + 4 : end.x - 4 - width;
  list->AddText(ImVec2(at, end.y - 8), colour, label.c_str());
}

struct Dot {
  double x, y;
  ImU32 colour;
  bool detected;
};

void drawDots(ImDrawList* list, const ui::Plot& plot, const std::vector<Dot>& dots) {
  for (const Dot& d : dots) {
    if (!(d.x > 0.0) || !(d.y > 0.0)) continue;
    if (d.detected) list->AddCircleFilled(plot.toScreen(d.x, d.y), 6.0f, d.colour);
    else list->AddCircle(plot.toScreen(d.x, d.y), 6.0f, d.colour, 0, 2.0f);
  }
}

// repose.png: each trial's window means of vx_bed over its time at the candidate angle
void drawRepose(const Plan& plan, const Survey& sv, const fs::path& root, std::vector<fs::path>& written) {
  std::vector<std::string> groups;
  for (const auto& [group, trials] : sv.trials) groups.push_back(group);
  if (!groups.empty()) {
    const int panels = static_cast<int>(groups.size());
    const fs::path path = root / "repose.png";
    ui::writeFigure(path, 960, 300 * panels, [&](ImVec2 size) {
      ImDrawList* list = ImGui::GetForegroundDrawList();
      for (int k = 0; k < panels; ++k) {
        const std::string& group = groups[k];
        const std::string title = fmt::format("repose {}: vx_bed per window; blue stops, red flows, gray undecided, yellow running, thin: seed 2{}",
                                              group,
                                              sv.brackets.count(group) ? fmt::format("; {} {:.2f}-{:.2f}", sv.brackets.at(group).overlap ? "overlap" : "bracket",
                                                                                     std::min(sv.brackets.at(group).stops, sv.brackets.at(group).flows),
                                                                                     std::max(sv.brackets.at(group).stops, sv.brackets.at(group).flows))
                                                                       : "");
        ui::Plot plot(list, ImVec2(10, 10 + 300.0f * k), ImVec2(size.x - 20, 280), ui::Axis{0.0, plan.steady.cap, false, "time at the angle, sqrt(d/g)"},
                      ui::Axis{1e-3, 10.0, true, ""}, title);
        for (const auto& p : sv.points) {
          if (p.spec.group != "repose " + group && p.spec.group != "repose " + group + " seed 2") continue;
          std::vector<double> t, v;
          for (std::size_t w = 0; w < p.windows.size(); ++w) {
            t.push_back((static_cast<double>(w) + 0.5) * plan.window);
            v.push_back(std::max(std::abs(p.windows[w].meanVx), 1e-3));
          }
          if (t.empty()) continue;
          plot.line(t, v, colourOf(p), p.spec.seed > 1 ? 1.0f : 2.5f);
          // The angle at the curve's end, kept inside the data area (to the end's left near the right edge).
          endLabel(list, plot, t.back(), v.back(), plan.steady.cap, colourOf(p), fmt::format("{:.2f}", p.spec.theta));
        }
        plot.line({0.0, plan.steady.cap}, {plan.steady.stopSpeed, plan.steady.stopSpeed}, ui::palette::kModel, 1.0f);
      }
    });
    written.push_back(path.filename());
  }
}

// flows.png: each flow's vx_bed per window over its time at its angle (equilibration, then any windows after a
// drifted record), one panel per kn and the depth beds, coloured by its state as the repose trials are; its distance
// above repose and its state at the curve's end
void drawFlows(const Plan& plan, const Survey& sv, const fs::path& root, std::vector<fs::path>& written) {
  std::vector<std::pair<std::string, std::vector<const PointStatus*>>> panels;
  for (double kn : plan.kn) panels.push_back({fmt::format("kn {:g}, N = {}", kn, plan.main.grains), {}});
  panels.push_back({fmt::format("depth series, kn {:g}", plan.depthKn), {}});
  for (const auto& p : sv.points) {
    if (p.spec.kind != PointKind::Flow || p.windows.empty() || p.spec.bed.sigma > 0.0) continue;
    if (p.spec.bed.name != plan.main.name) {
      panels.back().second.push_back(&p);
      continue;
    }
    for (std::size_t k = 0; k < plan.kn.size(); ++k) {
      if (p.spec.kn == plan.kn[k]) panels[k].second.push_back(&p);
    }
  }
  std::erase_if(panels, [](const auto& panel) { return panel.second.empty(); });
  if (panels.empty()) return;
  const int count = static_cast<int>(panels.size());
  const fs::path path = root / "flows.png";
  ui::writeFigure(path, 960, 300 * count, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    double longest = plan.steady.cap;
    for (const auto& [title, points] : panels) {
      for (const PointStatus* p : points) longest = std::max(longest, static_cast<double>(p->windows.size()) * plan.window);
    }
    for (int k = 0; k < count; ++k) {
      ui::Plot plot(list, ImVec2(10, 10 + 300.0f * k), ImVec2(size.x - 20, 280), ui::Axis{0.0, longest, false, "time at the angle, sqrt(d/g)"},
                    ui::Axis{1e-3, 10.0, true, ""},
                    fmt::format("flows, {}: vx_bed per window; red steady, blue stopped, gray undecided or drifted, yellow running",
                                panels[k].first));
      for (const PointStatus* p : panels[k].second) {
        std::vector<double> t, v;
        for (std::size_t w = 0; w < p->windows.size(); ++w) {
          t.push_back((static_cast<double>(w) + 0.5) * plan.window);
          v.push_back(std::max(std::abs(p->windows[w].meanVx), 1e-3));
        }
        plot.line(t, v, colourOf(*p), 2.5f);
        endLabel(list, plot, t.back(), v.back(), longest, colourOf(*p),
                 fmt::format("{:.2f} {}{}", p->spec.theta, p->spec.bed.name == plan.main.name ? "" : p->spec.bed.name + " ",
                             p->done() ? toString(p->state) : "running"));
      }
      plot.line({0.0, longest}, {plan.steady.stopSpeed, plan.steady.stopSpeed}, ui::palette::kModel, 1.0f);
    }
  });
  written.push_back(path.filename());
}

// frequency_kn.png, amplitude_kn.png: the main bed's records against kn, the paper's laws beside them
void drawKnLaws(const Plan& plan, const Survey& sv, const fs::path& root, std::vector<fs::path>& written) {
  std::vector<Dot> fDots, aDots;
  std::vector<double> xs, fs_, as;
  for (const auto& p : sv.points) {
    if (!p.record || p.spec.bed.name != plan.main.name || !(p.spec.kind == PointKind::Flow || p.spec.kind == PointKind::Rest)) continue;
    // The statements' own points: the flows at each distance above repose (not the ones beside them: a second seed,
    // the paper's angle) and the beds at rest.
    ImU32 colour = ui::palette::kSeries[2];
    bool rule = p.spec.kind == PointKind::Rest;
    for (std::size_t k = 0; k < plan.offsets.size() && k < 2; ++k) {
      if (p.spec.group == flowGroup(p.spec.kn, plan.offsets[k])) {
        colour = ui::palette::kSeries[k];
        rule = true;
      }
    }
    if (!rule) continue;
    const bool detected = detectionOf(plan, p).detected;
    fDots.push_back({p.spec.kn, p.record->fv, colour, detected});
    aDots.push_back({p.spec.kn, p.record->bandRms, colour, detected});
    xs.push_back(p.spec.kn);
    fs_.push_back(p.record->fv);
    as.push_back(p.record->bandRms);
  }
  if (!fDots.empty()) {
    for (const bool amplitude : {false, true}) {
      const fs::path path = root / (amplitude ? "amplitude_kn.png" : "frequency_kn.png");
      ui::writeFigure(path, 960, 480, [&](ImVec2 size) {
        ImDrawList* list = ImGui::GetForegroundDrawList();
        const ui::Axis ax = logAxis({plan.kn.front(), plan.kn.back()}, "kn d/mg");
        const ui::Axis ay = logAxis(amplitude ? as : fs_, amplitude ? "band r.m.s. of vz_bed, sqrt(gd)" : "f_v, cycles per sqrt(d/g)");
        ui::Plot plot(list, ImVec2(10, 10), ImVec2(size.x - 20, size.y - 20), ax, ay,
                      amplitude ? "amplitude against kn (filled: detected; rings: not a mode)" : "f_v against kn (filled: detected; rings: not a mode)");
        std::vector<double> lx, guide;
        const double ref = amplitude ? -1.0 : 0.5;
        // The paper's law through the geometric middle of the detected points.
        double sx = 0.0, sy = 0.0;
        int n = 0;
        for (const Dot& d : amplitude ? aDots : fDots) {
          if (d.detected && d.y > 0.0) sx += std::log(d.x), sy += std::log(d.y), ++n;
        }
        if (n > 0) {
          for (double v = ax.min; v <= ax.max * 1.0001; v *= std::pow(ax.max / ax.min, 0.05)) {
            lx.push_back(v);
            guide.push_back(std::exp(sy / n + ref * (std::log(v) - sx / n)));
          }
          plot.line(lx, guide, ui::palette::kModel, 1.5f);
        }
        drawDots(list, plot, amplitude ? aDots : fDots);
        std::vector<std::pair<std::string, ImU32>> legend;
        for (std::size_t k = 0; k < plan.offsets.size() && k < 2; ++k) legend.push_back({fmt::format("flow, repose {:+g}", plan.offsets[k]), ui::palette::kSeries[k]});
        legend.push_back({"bed at rest", ui::palette::kSeries[2]});
        legend.push_back({amplitude ? "the paper: 1/kn" : "the paper: sqrt(kn)", ui::palette::kModel});
        plot.legend(legend);
      });
      written.push_back(path.filename());
    }
  }
}

// frequency_depth.png: the flows' frequency against depth at the depth series' kn, 1/nL beside it
void drawDepth(const Plan& plan, const Survey& sv, const fs::path& root, std::vector<fs::path>& written) {
  std::vector<Dot> dDots;
  std::vector<double> nls, dfs;
  for (const auto& p : sv.points) {
    if (!p.record || p.spec.kind != PointKind::Flow || p.spec.kn != plan.depthKn) continue;
    const bool depth = p.spec.group.rfind("depth", 0) == 0 || p.spec.group == flowGroup(p.spec.kn, plan.offsets.front());
    if (!depth || p.spec.bed.sigma > 0.0) continue;
    dDots.push_back({p.record->layers, p.record->fv, ui::palette::kSeries[0], detectionOf(plan, p).detected});
    nls.push_back(p.record->layers);
    dfs.push_back(p.record->fv);
  }
  if (!dDots.empty()) {
    const fs::path path = root / "frequency_depth.png";
    ui::writeFigure(path, 960, 480, [&](ImVec2 size) {
      ImDrawList* list = ImGui::GetForegroundDrawList();
      const ui::Axis ax = logAxis(nls, "nL");
      const ui::Axis ay = logAxis(dfs, "f_v, cycles per sqrt(d/g)");
      ui::Plot plot(list, ImVec2(10, 10), ImVec2(size.x - 20, size.y - 20), ax, ay,
                    fmt::format("f_v against depth at kn = {:g} (filled: detected; rings: not a mode)", plan.depthKn));
      std::vector<double> lx, guide;
      for (double v = ax.min; v <= ax.max * 1.0001; v *= std::pow(ax.max / ax.min, 0.05)) {
        lx.push_back(v);
        guide.push_back(dDots.front().y * dDots.front().x / v);
      }
      plot.line(lx, guide, ui::palette::kModel, 1.5f);
      drawDots(list, plot, dDots);
      plot.legend({{"flows", ui::palette::kSeries[0]}, {"the paper: 1/nL", ui::palette::kModel}});
    });
    written.push_back(path.filename());
  }
}

// mode_shape_rest.png: each detected bed at rest's mode shape (amplitude against the top layer's, from its record's
// analysis.json) over the height between the base and the surface, the quarter wave beside it
void drawRestShapes(const Plan& plan, const Survey& sv, const fs::path& root, std::vector<fs::path>& written) {
  struct Shape {
    std::string label;
    std::vector<double> height, amplitude, quarter;
  };
  std::vector<Shape> shapes;
  for (const auto& p : sv.points) {
    if (p.spec.kind != PointKind::Rest || p.spec.bed.name != plan.main.name || !p.record || !detectionOf(plan, p).detected) continue;
    std::ifstream in((p.recordFolder.empty() ? root / p.spec.name / "record" : p.recordFolder) / "analysis.json");
    const nlohmann::json a = nlohmann::json::parse(in, nullptr, false);
    if (a.is_discarded() || !a.contains("mode_shape") || !a.contains("base_height") || !a.contains("surface_height")) continue;
    const auto number = [](const nlohmann::json& j, const char* key) {
      return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
    };
    const double base = number(a, "base_height"), height = number(a, "surface_height") - base;
    if (!(height > 0.0)) continue;
    Shape s{fmt::format("kn {:g}: f_v {:.3f}, {:.3f} r.m.s. off", p.spec.kn, p.record->fv, p.record->shapeDeviation), {}, {}, {}};
    for (const auto& l : a["mode_shape"]) {
      // A layer with an unmeasured value (null in the file) breaks the curve there.
      s.height.push_back((number(l, "z") - base) / height);
      s.amplitude.push_back(number(l, "amplitude"));
      s.quarter.push_back(number(l, "quarter_wave"));
    }
    shapes.push_back(std::move(s));
  }
  if (shapes.empty()) return;
  const fs::path path = root / "mode_shape_rest.png";
  ui::writeFigure(path, 640, 560, [&](ImVec2 size) {
    ImDrawList* list = ImGui::GetForegroundDrawList();
    ui::Plot plot(list, ImVec2(10, 10), ImVec2(size.x - 20, size.y - 20), ui::Axis{0.0, 1.15, false, "vz amplitude against the top layer's"},
                  ui::Axis{0.0, 1.05, false, "height above the base / bed height"}, "the beds at rest: measured mode shapes and the quarter wave");
    std::vector<std::pair<std::string, ImU32>> legend;
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const ImU32 colour = ui::palette::kSeries[k % 3];
      plot.line(shapes[k].quarter, shapes[k].height, ui::palette::kModel, 1.0f);
      plot.line(shapes[k].amplitude, shapes[k].height, colour, 2.5f);
      for (std::size_t i = 0; i < shapes[k].height.size(); ++i) {
        if (std::isfinite(shapes[k].amplitude[i]) && std::isfinite(shapes[k].height[i])) plot.dot(shapes[k].amplitude[i], shapes[k].height[i], colour, 3.0f);
      }
      legend.push_back({shapes[k].label, colour});
    }
    legend.push_back({"quarter wave sin(pi z / 2H)", ui::palette::kModel});
    plot.legend(legend);
  });
  written.push_back(path.filename());
}

}  // namespace

std::vector<fs::path> writeFigures(const Plan& plan, const Survey& sv, const fs::path& root) {
  std::vector<fs::path> written;
  drawRepose(plan, sv, root, written);
  drawFlows(plan, sv, root, written);
  drawKnLaws(plan, sv, root, written);
  drawDepth(plan, sv, root, written);
  drawRestShapes(plan, sv, root, written);
  return written;
}

}  // namespace booming::study

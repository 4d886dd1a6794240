// The speed/accuracy study's chart: error against cost, one curve per knob, from docs/accuracy/study.csv
// (bench/accuracy_table.py). Six panels and a seventh: the mode frequency's and the mean kinetic energy's relative error
// against the run's wall time, for the oscillation bed, the teaching demo and its bed at rest; below them the
// two-grain restitution's error against the cost of each t_c/dt. The reference run of each curve (t_c/dt 200,
// all grains: error 0 by definition) is a ring on the bottom edge, joined by no line; a frequency whose peak the
// spectrum does not resolve from its neighbours (f_significant false) is a ring too: its error is noise.
//   accuracy_chart study.csv study.png
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "ui/figure.hpp"
#include "ui/plot.hpp"

namespace {

const ImU32 kLabel = IM_COL32(185, 185, 185, 255);  // a point's knob value, readable on the dark panel

struct Row {
  std::string workload, knob, value;
  double wall = 0, fErr = 0, keErr = 0, restitutionErr = 0;
  bool fSignificant = true;
};

std::vector<Row> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) names.push_back(line);
  auto column = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  std::vector<Row> rows;
  std::string text;
  while (std::getline(in, text)) {
    std::vector<std::string> cells;
    for (std::stringstream ss(text); std::getline(ss, line, ',');) cells.push_back(line);
    Row r;
    r.workload = cells[column("workload")];
    r.knob = cells[column("knob")];
    r.value = cells[column("value")];
    r.wall = std::stod(cells[column("wall_s")]);
    r.fErr = std::stod(cells[column("f_err")]);
    r.keErr = std::stod(cells[column("ke_err")]);
    r.restitutionErr = std::stod(cells[column("restitution_err")]);
    r.fSignificant = cells[column("f_significant")] == "True";
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: accuracy_chart study.csv study.png\n");
    return 2;
  }
  const std::vector<Row> rows = readCsv(argv[1]);
  const std::map<std::string, ImU32> colours = {{"tc_over_dt", IM_COL32(31, 119, 180, 255)},
                                                {"skin", IM_COL32(255, 127, 14, 255)},
                                                {"friction", IM_COL32(214, 39, 40, 255)},
                                                {"ledger", IM_COL32(148, 103, 189, 255)},
                                                {"grains", IM_COL32(44, 160, 44, 255)}};
  booming::ui::writeFigure(argv[2], 1400, 1800, [&](ImVec2 size) {
    const ImVec2 grid(size.x, size.y * 1400.0f / 1800.0f);
    ImDrawList* list = ImGui::GetForegroundDrawList();
    const char* workloads[] = {"oscillation", "demo", "rest"};
    const char* titles[] = {"oscillation bed (N 8000, kn 2e5, theta 20)", "teaching demo (N 2400, kn 2e5, theta 10)",
                            "the demo's bed at rest (theta 0)"};
    for (int w = 0; w < 3; ++w) {
      for (int q = 0; q < 2; ++q) {
        double lo = 1e300, hi = 0;
        for (const Row& r : rows) {
          if (r.workload == workloads[w]) lo = std::min(lo, r.wall), hi = std::max(hi, r.wall);
        }
        if (hi <= 0.0) continue;  // a workload not run
        booming::ui::Axis x{std::pow(10.0, std::floor(std::log10(lo))), std::pow(10.0, std::ceil(std::log10(hi))), true,
                            "wall time of the run stage, s"};
        booming::ui::Axis y{1e-5, 1.0, true, q == 0 ? "relative error of the mode frequency" : "relative error of the mean KE"};
        const ImVec2 at(10.0f + 0.5f * grid.x * static_cast<float>(q), 10.0f + grid.y / 3.0f * static_cast<float>(w));
        booming::ui::Plot plot(list, at, ImVec2(0.5f * grid.x - 20.0f, grid.y / 3.0f - 20.0f), x, y,
                               std::string(titles[w]) + (q == 0 ? ": frequency (ring: not resolved)" : ": mean kinetic energy"));
        std::vector<std::pair<std::string, ImU32>> legend;
        for (const auto& [knob, colour] : colours) {
          std::vector<Row> pts;
          for (const Row& r : rows) {
            if (r.workload == workloads[w] && r.knob == knob) pts.push_back(r);
          }
          if (pts.empty()) continue;
          std::sort(pts.begin(), pts.end(), [](const Row& a, const Row& b) { return a.wall < b.wall; });
          std::vector<double> xs, ys;
          for (const Row& r : pts) {
            const double error = q == 0 ? r.fErr : r.keErr;
            const bool reference = error <= 0.0;
            const double shown = std::max(1e-5, error);
            if (!reference) xs.push_back(r.wall), ys.push_back(shown);
            plot.dot(r.wall, shown, colour, 5.0f, !reference && (q != 0 || r.fSignificant));
            const ImVec2 p = plot.toScreen(r.wall, shown);
            const std::string label = reference ? r.value + " (reference)" : r.value;
            const float width = ImGui::CalcTextSize(label.c_str()).x;
            const float right = plot.toScreen(x.max, 1.0).x;  // kept inside the data area
            list->AddText(ImVec2(p.x + 6.0f + width <= right ? p.x + 6.0f : p.x - 6.0f - width, p.y - 16.0f), kLabel,
                          label.c_str());
          }
          if (pts.size() > 1) plot.line(xs, ys, colour, 1.5f);
          legend.emplace_back(knob == "tc_over_dt" ? "t_c/dt" : knob, colour);
        }
        plot.legend(legend);
      }
    }
    // The deterministic one: the two-grain restitution's error against t_c/dt's cost, per workload.
    booming::ui::Axis x{1.0, 1000.0, true, "wall time of the run stage, s"};
    booming::ui::Axis y{1e-5, 1.0, true, "relative error of the two-grain restitution e_n"};
    booming::ui::Plot plot(list, ImVec2(10.0f, grid.y + 10.0f), ImVec2(size.x - 20.0f, size.y - grid.y - 20.0f), x, y,
                           "two-grain restitution against cost (t_c/dt = 10, 20, 50, 100, 200)");
    const ImU32 workloadColours[] = {IM_COL32(31, 119, 180, 255), IM_COL32(255, 127, 14, 255), IM_COL32(44, 160, 44, 255)};
    std::vector<std::pair<std::string, ImU32>> legend;
    for (int w = 0; w < 3; ++w) {
      std::vector<double> xs, ys;
      for (const Row& r : rows) {
        if (r.workload != workloads[w] || r.knob != "tc_over_dt") continue;
        xs.push_back(r.wall);
        ys.push_back(std::max(1e-5, r.restitutionErr));
        plot.dot(xs.back(), ys.back(), workloadColours[w]);
        const ImVec2 p = plot.toScreen(xs.back(), ys.back());
        list->AddText(ImVec2(p.x + 6.0f, p.y - 16.0f), kLabel, r.value.c_str());
      }
      if (xs.empty()) continue;
      std::vector<std::size_t> order(xs.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return xs[a] < xs[b]; });
      std::vector<double> sx, sy;
      for (std::size_t i : order) sx.push_back(xs[i]), sy.push_back(ys[i]);
      plot.line(sx, sy, workloadColours[w], 1.5f);
      legend.emplace_back(workloads[w], workloadColours[w]);
    }
    plot.legend(legend);
  });
  std::printf("wrote %s\n", argv[2]);
  return 0;
}

#include "app/hertz_command.hpp"

#include <numbers>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "io/json.hpp"

#ifdef BOOMING_WITH_RENDER
#include "ui/figure.hpp"
#include "ui/plot.hpp"
#endif

namespace booming::app {

namespace {

constexpr double kPi = std::numbers::pi;

struct Estimate {
  double k = 0.0;           // m^(2/3)
  double knStar = 0.0;      // kn d / mg
  double knNewtons = 0.0;   // N/m
  double overlap = 0.0;     // m
  double chainStar = 0.0;   // sqrt(kn*) / (4 nL), sqrt(g/d)
  double chainHz = 0.0;
  double softening = 0.0;   // kn / kn' that brings the chain frequency to the dunes' frequency
};

Estimate estimate(const HertzOptions& o, analysis::HertzContact contact) {
  Estimate e;
  e.k = analysis::hertzK(o.material, contact);
  e.knStar = analysis::hertzStiffness(e.k, o.layers, o.diameter);
  const double mass = o.material.density * kPi * std::pow(o.diameter, 3) / 6.0;
  e.knNewtons = e.knStar * mass * o.material.gravity / o.diameter;
  e.overlap = analysis::hertzOverlap(e.k, o.layers, o.diameter);
  e.chainStar = std::sqrt(e.knStar) / (4.0 * o.layers);
  e.chainHz = e.chainStar * std::sqrt(o.material.gravity / o.diameter);
  e.softening = std::pow(e.chainHz / o.dunes, 2);
  return e;
}

#ifdef BOOMING_WITH_RENDER
// The paper's Fig. 4: kn d/mg from the Hertz law against d, log-log, for nL = 10, 100, 500, 1000 (paper's
// prefactor solid, sphere-sphere dashed by a thinner line), with the simulated range 2e4 - 2e6 shaded.
void plotFigure(const HertzOptions& o) {
  const std::vector<double> depths = {10.0, 100.0, 500.0, 1000.0};
  const ImU32 colours[] = {IM_COL32(120, 190, 255, 255), IM_COL32(140, 230, 140, 255), IM_COL32(255, 190, 90, 255),
                           IM_COL32(255, 110, 110, 255)};
  std::vector<double> d;
  for (double x = 1e-5; x <= 2e-3 * 1.0001; x *= std::pow(10.0, 0.02)) d.push_back(x);
  ui::writeFigure(o.plot, 960, 640, [&](ImVec2 size) {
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
      for (auto contact : {analysis::HertzContact::Paper, analysis::HertzContact::SphereSphere}) {
        const double kk = analysis::hertzK(o.material, contact);
        std::vector<double> kn;
        for (double x : d) kn.push_back(analysis::hertzStiffness(kk, depths[k], x));
        plot.line(d, kn, colours[k], contact == analysis::HertzContact::Paper ? 3.0f : 1.2f);
      }
      legend.push_back({fmt::format("nL = {:g}", depths[k]), colours[k]});
    }
    plot.marker(o.diameter, IM_COL32(230, 230, 230, 255), fmt::format("d = {:g} um", o.diameter * 1e6), true, 0.0f);
    plot.legend(legend);
  });
}
#endif

}  // namespace

int hertzCommand(const HertzOptions& o) {
  if (!(o.diameter > 0.0) || !(o.layers > 0.0) || !(o.material.young > 0.0) || !(o.material.density > 0.0) ||
      !(o.material.gravity > 0.0) || !(o.material.poisson > -1.0 && o.material.poisson < 0.5)) {
    throw std::invalid_argument("hertz: --diameter, --layers, --young, --density and --gravity must be positive and "
                                "--poisson within (-1, 0.5)");
  }
  const Estimate paper = estimate(o, analysis::HertzContact::Paper);
  const Estimate spheres = estimate(o, analysis::HertzContact::SphereSphere);
  const Estimate& chosen = o.contact == "sphere-sphere" ? spheres : paper;
  const double unitHz = std::sqrt(o.material.gravity / o.diameter);
  if (o.json) {
    const auto block = [](const Estimate& e) {
      using io::significant;
      return io::Json{{"K", significant(e.k, 6)},
                      {"kn_star", significant(e.knStar, 6)},
                      {"kn_newtons_per_metre", significant(e.knNewtons, 6)},
                      {"overlap_m", significant(e.overlap, 6)},
                      {"chain_frequency", significant(e.chainStar, 6)},
                      {"chain_hz", significant(e.chainHz, 6)},
                      {"softening_for_dunes", significant(e.softening, 6)}};
    };
    io::Json j;
    j["diameter_m"] = io::significant(o.diameter, 6);
    j["layers"] = io::significant(o.layers, 6);
    j["young_pa"] = io::significant(o.material.young, 6);
    j["poisson"] = io::significant(o.material.poisson, 6);
    j["density"] = io::significant(o.material.density, 6);
    j["gravity"] = io::significant(o.material.gravity, 6);
    j["sqrt_g_over_d_hz"] = io::significant(unitHz, 6);
    j["dunes_hz"] = io::significant(o.dunes, 6);
    j["contact"] = o.contact;
    j["paper"] = block(paper);
    j["sphere_sphere"] = block(spheres);
    j["units"] = "K m^(2/3); kn_star = kn d/(m g); chain frequency sqrt(kn*)/(4 nL) in sqrt(g/d)";
    fmt::print("{}", io::jsonText(j));
  } else {
    fmt::print("Hertz estimate for glass-like grains: E = {:g} Pa, nu = {:g}, rho = {:g} kg/m^3, g = {:g} m/s^2\n",
               o.material.young, o.material.poisson, o.material.density, o.material.gravity);
    fmt::print("d = {:g} um, nL = H/d = {:g}: sqrt(g/d) = {:.1f} Hz\n", o.diameter * 1e6, o.layers, unitHz);
    fmt::print("{:<28} {:>14} {:>14}\n", "", "paper (Eq. 1)", "sphere-sphere");
    fmt::print("{:<28} {:>14.4g} {:>14.4g}\n", "K, m^(2/3)", paper.k, spheres.k);
    fmt::print("{:<28} {:>14.4g} {:>14.4g}\n", "kn d / mg at the base", paper.knStar, spheres.knStar);
    fmt::print("{:<28} {:>14.4g} {:>14.4g}\n", "kn, N/m", paper.knNewtons, spheres.knNewtons);
    fmt::print("{:<28} {:>14.4g} {:>14.4g}\n", "overlap, nm", paper.overlap * 1e9, spheres.overlap * 1e9);
    fmt::print("{:<28} {:>14.4g} {:>14.4g}\n", "chain f, sqrt(g/d)", paper.chainStar, spheres.chainStar);
    fmt::print("{:<28} {:>14.1f} {:>14.1f}\n", "chain f, Hz", paper.chainHz, spheres.chainHz);
    fmt::print("{:<28} {:>14.3g} {:>14.3g}\n", fmt::format("softer by, for {:g} Hz", o.dunes), paper.softening,
               spheres.softening);
    fmt::print("The sphere-sphere prefactor gives K {:.1f}% lower and kn {:.1f}% lower than the paper's form. With the "
               "{} prefactor the chain model (f = sqrt(kn)/(4 nL)) puts a bed of {:g} layers at {:.0f} Hz: contacts "
               "{:.3g} times softer would bring it to {:g} Hz.\n",
               100.0 * (1.0 - spheres.k / paper.k), 100.0 * (1.0 - spheres.knStar / paper.knStar), o.contact,
               o.layers, chosen.chainHz, chosen.softening, o.dunes);
  }
  if (!o.plot.empty()) {
#ifdef BOOMING_WITH_RENDER
    plotFigure(o);
    if (!o.json) fmt::print("wrote {} (the paper's Fig. 4)\n", o.plot.string());
#else
    throw std::invalid_argument("hertz --plot needs the renderer: build with BOOMING_BUILD_RENDER=ON");
#endif
  }
  return 0;
}

}  // namespace booming::app

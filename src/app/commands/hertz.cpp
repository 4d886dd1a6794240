// booming hertz: the paper's Hertz estimate (its Eq. 1 and the numbers that follow) for a grain diameter and
// a depth: K, kn d/mg, kn in N/m, the overlap, sqrt(g/d) in Hz, the chain model's frequency there and the
// softening that would bring it to the ~90 Hz of singing dunes; both Hertz prefactors side by side; as
// text or JSON, and the paper's Fig. 4 (kn d/mg against d for several depths) as a PNG.

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/hertz.hpp"
#include "app/commands/commands.hpp"
#include "io/json.hpp"

#ifdef BOOMING_WITH_RENDER
#include "analysis/figures.hpp"
#endif

namespace booming::app::commands {

namespace {

struct HertzOptions {
  double diameter = 200e-6;  // m
  double layers = 500.0;     // nL = H/d
  analysis::Material material;
  std::string contact = "paper";  // paper | sphere-sphere: the one the summary line uses
  double dunes = 90.0;       // Hz, the singing dunes' frequency to compare with
  bool json = false;
  std::filesystem::path plot;  // the paper's Fig. 4 as PNG (empty: none)
};

analysis::HertzEstimate estimate(const HertzOptions& o, analysis::HertzContact contact) {
  return analysis::hertzEstimate(o.material, contact, o.layers, o.diameter, o.dunes);
}

int hertzCommand(const HertzOptions& o) {
  if (!(o.diameter > 0.0) || !(o.layers > 0.0) || !(o.material.young > 0.0) || !(o.material.density > 0.0) ||
      !(o.material.gravity > 0.0) || !(o.material.poisson > -1.0 && o.material.poisson < 0.5)) {
    throw std::invalid_argument("hertz: --diameter, --layers, --young, --density and --gravity must be positive and "
                                "--poisson within (-1, 0.5)");
  }
  const analysis::HertzEstimate paper = estimate(o, analysis::HertzContact::Paper);
  const analysis::HertzEstimate spheres = estimate(o, analysis::HertzContact::SphereSphere);
  const analysis::HertzEstimate& chosen = o.contact == "sphere-sphere" ? spheres : paper;
  const double unitHz = std::sqrt(o.material.gravity / o.diameter);
  if (o.json) {
    const auto block = [](const analysis::HertzEstimate& e) {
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
    analysis::writeHertzFigure(o.plot, o.material, o.diameter);
    if (!o.json) fmt::print("wrote {} (the paper's Fig. 4)\n", o.plot.string());
#else
    throw std::invalid_argument("hertz --plot needs the renderer: build with BOOMING_BUILD_RENDER=ON");
#endif
  }
  return 0;
}

}  // namespace

Command addHertz(CLI::App& cli) {
  auto o = std::make_shared<HertzOptions>();
  auto* cmd = cli.add_subcommand("hertz", "The paper's Hertz estimate for real grains: K, kn d/mg, kn in N/m, the "
                                          "overlap, the chain model's Hz and the softening for the dunes' Hz");
  cmd->add_option("--diameter", o->diameter, "Grain diameter d, m")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--layers", o->layers, "Depth of the bed nL = H/d")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--young", o->material.young, "Young's modulus E, Pa (glass)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--poisson", o->material.poisson, "Poisson ratio nu")->capture_default_str()->check(CLI::Range(-0.99, 0.49));
  cmd->add_option("--density", o->material.density, "Grain density rho, kg/m^3")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--gravity", o->material.gravity, "g, m/s^2 (the paper's 10)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--contact", o->contact, "paper (Eq. 1, sphere on flat) | sphere-sphere")
      ->capture_default_str()
      ->check(CLI::IsMember({"paper", "sphere-sphere"}));
  cmd->add_option("--dunes", o->dunes, "The singing dunes' frequency to compare with, Hz")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print JSON");
  cmd->add_option("--plot", o->plot, "Write the paper's Fig. 4 (kn d/mg against d) as PNG");
  return {cmd, [o](const Globals&) { return hertzCommand(*o); }};
}

}  // namespace booming::app::commands

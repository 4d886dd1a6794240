#pragma once
// booming hertz: the paper's Hertz estimate (its Eq. 1 and the numbers that follow) for a grain diameter and
// a depth: K, kn d/mg, kn in N/m, the overlap, sqrt(g/d) in Hz, the chain model's frequency there and the
// softening that would bring it to the ~90 Hz of singing dunes; both Hertz prefactors side by side; as
// text or JSON, and the paper's Fig. 4 (kn d/mg against d for several depths) as a PNG.

#include <filesystem>
#include <string>

#include "analysis/hertz.hpp"

namespace booming::app {

struct HertzOptions {
  double diameter = 200e-6;  // m
  double layers = 500.0;     // nL = H/d
  analysis::Material material;
  std::string contact = "paper";  // paper | sphere-sphere: the one the summary line uses
  double dunes = 90.0;       // Hz, the singing dunes' frequency to compare with
  bool json = false;
  std::filesystem::path plot;  // the paper's Fig. 4 as PNG (empty: none)
};

int hertzCommand(const HertzOptions& options);

}  // namespace booming::app

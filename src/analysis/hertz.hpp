#pragma once
// The paper's Hertz estimate of the stiffness that real grains present to small vibrations, and the
// scaling laws that carry a simulated frequency to a real bed. SI units where marked, else the paper's.
//   Hertz law (paper Eq. 1, sphere on flat):  F = E sqrt(2d) / (3 (1 - nu^2)) delta^{3/2}
//   two spheres of diameter d:                F = E sqrt(d)  / (3 (1 - nu^2)) delta^{3/2}
//   kn d / mg = K nL^{1/3} / d^{2/3},  K = 3/2 [2 sqrt(2) E / (pi (1 - nu^2) rho g)]^{2/3}  (paper)
//   overlap delta = 3 d^{5/3} nL^{2/3} / (2 K)

namespace booming::analysis {

struct Material {
  double young = 50e9;     // Pa (glass)
  double poisson = 0.2;
  double density = 2.4e3;  // kg/m^3
  double gravity = 10.0;   // m/s^2 (the paper's value)
};

enum class HertzContact { Paper, SphereSphere };

// K in m^(2/3): 2.34e4 for glass with the paper's prefactor, 2^(-1/3) of it (1.86e4) for two spheres.
double hertzK(const Material& material, HertzContact contact = HertzContact::Paper);
// kn d / mg for grains of diameter `diameter` (m) under nL layers.
double hertzStiffness(double k, double layers, double diameter);
// The overlap of a contact that carries nL grains, m.
double hertzOverlap(double k, double layers, double diameter);

// The numbers of the estimate for grains of diameter `diameter` (m) under nL layers, and the softening that would
// bring the chain model to the singing dunes' `dunes` Hz.
struct HertzEstimate {
  double k = 0.0;          // K, m^(2/3)
  double knStar = 0.0;     // kn d / mg
  double knNewtons = 0.0;  // kn, N/m
  double overlap = 0.0;    // m
  double chainStar = 0.0;  // the chain model sqrt(kn*) / (4 nL), sqrt(g/d)
  double chainHz = 0.0;    // the same, Hz
  double softening = 0.0;  // kn / kn' that brings the chain frequency to `dunes`
};
HertzEstimate hertzEstimate(const Material& material, HertzContact contact, double layers, double diameter, double dunes);

// f proportional to sqrt(kn) and to 1/nL (the chain model and the paper's measurements): a frequency
// measured at (kn, nL) carried to (knTarget, layersTarget), in the same units.
double extrapolateFrequency(double frequency, double kn, double layers, double knTarget, double layersTarget);

}  // namespace booming::analysis

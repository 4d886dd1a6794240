#include "analysis/hertz.hpp"

#include <numbers>
#include <cmath>

#include "core/units.hpp"

namespace booming::analysis {

namespace {
using core::kPi;
}

double hertzK(const Material& m, HertzContact contact) {
  const double paper = 1.5 * std::pow(2.0 * std::sqrt(2.0) * m.young / (kPi * (1.0 - m.poisson * m.poisson) * m.density * m.gravity),
                                      2.0 / 3.0);
  // sqrt(d) instead of sqrt(2d) in the force: the force constant is 2^(-1/2) of the paper's, K scales
  // like its 2/3 power.
  return contact == HertzContact::Paper ? paper : paper * std::pow(2.0, -1.0 / 3.0);
}

double hertzStiffness(double k, double layers, double diameter) {
  return k * std::cbrt(layers) / std::pow(diameter, 2.0 / 3.0);
}

double hertzOverlap(double k, double layers, double diameter) {
  return 3.0 * std::pow(diameter, 5.0 / 3.0) * std::pow(layers, 2.0 / 3.0) / (2.0 * k);
}

double extrapolateFrequency(double frequency, double kn, double layers, double knTarget, double layersTarget) {
  return frequency * std::sqrt(knTarget / kn) * layers / layersTarget;
}

HertzEstimate hertzEstimate(const Material& material, HertzContact contact, double layers, double diameter, double dunes) {
  HertzEstimate e;
  e.k = hertzK(material, contact);
  e.knStar = hertzStiffness(e.k, layers, diameter);
  const double mass = material.density * kPi * std::pow(diameter, 3) / 6.0;
  e.knNewtons = e.knStar * mass * material.gravity / diameter;
  e.overlap = hertzOverlap(e.k, layers, diameter);
  e.chainStar = std::sqrt(e.knStar) / (4.0 * layers);
  e.chainHz = e.chainStar * std::sqrt(material.gravity / diameter);
  e.softening = std::pow(e.chainHz / dunes, 2);
  return e;
}

}  // namespace booming::analysis

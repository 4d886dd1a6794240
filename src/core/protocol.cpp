#include "core/protocol.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/contact_laws.hpp"
#include "core/packing.hpp"
#include "core/units.hpp"

namespace booming::core {

Particles makePourLattice(const PourSpec& spec, std::mt19937_64& rng, Box& box) {
  box.lx = spec.lx;
  box.ly = spec.ly;
  box.lz = 0.0;
  const double largest = 1.0 + spec.sigma;
  if (!(spec.spacing >= largest)) {
    throw ParameterError("pour.spacing must be at least the largest diameter 1 + sigma");
  }
  const int perX = static_cast<int>(std::floor(spec.lx / spec.spacing));
  const int perY = static_cast<int>(std::floor(spec.ly / spec.spacing));
  if (perX < 1 || perY < 1) throw ParameterError("the box is narrower than one pour.spacing");
  const std::vector<double> diameters = polydisperseDiameters(spec.count, spec.sigma, rng);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  // The jitter leaves at least 0.01 d between lattice neighbours of the largest diameter.
  const double jitter = std::max(0.0, 0.5 * (spec.spacing - largest) - 0.005);
  Particles p;
  p.reserve(spec.count);
  const double ax = spec.lx / perX;
  const double ay = spec.ly / perY;
  for (std::size_t k = 0; k < spec.count; ++k) {
    const std::size_t layer = k / static_cast<std::size_t>(perX * perY);
    const int inLayer = static_cast<int>(k % static_cast<std::size_t>(perX * perY));
    const double x = (inLayer % perX + 0.5) * ax + jitter * unit(rng);
    const double y = (inLayer / perX + 0.5) * ay + jitter * unit(rng);
    const double z = 0.5 * largest + 0.01 + spec.spacing * static_cast<double>(layer) + jitter * (unit(rng) + 1.0) * 0.5;
    const double d = diameters[k];
    p.add(static_cast<std::int64_t>(k + 1), std::fmod(x + spec.lx, spec.lx), std::fmod(y + spec.ly, spec.ly), z,
          0.5 * d, d * d * d, false, 1);
    p.vx.back() = spec.speed * unit(rng);
    p.vy.back() = spec.speed * unit(rng);
    p.vz.back() = spec.speed * unit(rng);
  }
  return p;
}

std::size_t fixGrainsNearFloor(Particles& p, double floorZ, double gap) {
  std::size_t fixedNow = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.fixed[i] || p.z[i] - p.radius[i] - floorZ >= gap) continue;
    p.fixed[i] = 1;
    p.type[i] = 2;
    p.vx[i] = p.vy[i] = p.vz[i] = 0.0;
    p.wx[i] = p.wy[i] = p.wz[i] = 0.0;
    ++fixedNow;
  }
  return fixedNow;
}

std::size_t fixFallenGrains(Engine& engine, double gap) {
  const Particles& p = engine.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.fixed[i] && p.z[i] - p.radius[i] < gap) return fixGrainsNearFloor(engine.editParticles(), 0.0, gap);
  }
  return 0;
}

double lightestMass(const Particles& particles) {
  double m = std::numeric_limits<double>::infinity();
  for (double v : particles.mass) m = std::min(m, v);
  return std::isfinite(m) ? m : 1.0;
}

std::size_t mobileCount(const Particles& p) {
  return static_cast<std::size_t>(std::count(p.fixed.begin(), p.fixed.end(), std::uint8_t{0}));
}

double layerCount(const Particles& p, const Box& box) {
  return static_cast<double>(mobileCount(p)) / (box.lx * box.ly);
}

double chainModeFrequency(double kn, double layers) { return std::sqrt(kn) / (4.0 * layers); }

double chainModeFrequency(const ContactParams& contact, double layers) {
  if (contact.law == NormalLaw::Hooke) return chainModeFrequency(contact.kn, layers);
  constexpr double kReff = 0.25;
  const auto force = [&](double overlap) { return normalContactForce(contact, overlap, 0.0, kReff, 0.5); };
  const int n = std::max(1, static_cast<int>(std::lround(layers)));
  // Stiffness of contact j (from the top, j = 1..n) at the overlap that carries j.
  std::vector<double> k(static_cast<std::size_t>(n) + 1, 0.0);
  for (int j = 1; j <= n; ++j) {
    double lo = 0.0, hi = 1e-12;
    while (force(hi) < j) hi *= 2.0;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (force(mid) < j ? lo : hi) = mid;
    }
    const double delta = 0.5 * (lo + hi), h = 1e-6 * delta;
    k[static_cast<std::size_t>(j)] = (force(delta + h) - force(delta - h)) / (2.0 * h);
  }
  // Grain i (i = 1 top .. n bottom) sits on contact i and carries contact i - 1 above it; the bottom contact n
  // joins grain n to the fixed base.
  Eigen::MatrixXd stiffness = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    stiffness(i, i) = k[static_cast<std::size_t>(i) + 1] + (i > 0 ? k[static_cast<std::size_t>(i)] : 0.0);
    if (i > 0) stiffness(i, i - 1) = stiffness(i - 1, i) = -k[static_cast<std::size_t>(i)];
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(stiffness, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, solver.eigenvalues().minCoeff())) / (2.0 * kPi);
}

}  // namespace booming::core

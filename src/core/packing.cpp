#include "core/packing.hpp"

#include <cmath>

#include "core/units.hpp"

namespace booming::core {

std::vector<double> polydisperseDiameters(std::size_t n, double sigma, std::mt19937_64& rng) {
  if (!(sigma >= 0.0 && sigma < 1.0)) {
    throw ParameterError("sigma must be in [0, 1): diameters are uniform in [d(1 - sigma), d(1 + sigma)]");
  }
  std::uniform_real_distribution<double> uniform(1.0 - sigma, 1.0 + sigma);
  std::vector<double> out(n);
  for (auto& d : out) d = sigma > 0.0 ? uniform(rng) : 1.0;
  return out;
}

Particles makeChuteBed(const ChuteBedSpec& spec, Box& box) {
  box.lx = spec.lx;
  box.ly = spec.ly;
  box.lz = 0.0;
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Particles p;
  std::int64_t id = 1;
  // Rough base: spacing ~1 d, jitter 0.15 d in-plane and 0.2 d in height; its grains are fixed and never
  // interact with one another, so their mutual overlaps do not matter.
  const int baseX = static_cast<int>(std::floor(spec.lx));
  const int baseY = static_cast<int>(std::floor(spec.ly));
  for (int i = 0; i < baseX; ++i) {
    for (int j = 0; j < baseY; ++j) {
      const double x = (i + 0.5) * spec.lx / baseX + 0.15 * unit(rng);
      const double y = (j + 0.5) * spec.ly / baseY + 0.15 * unit(rng);
      const double z = 0.5 + 0.2 * unit(rng);
      p.add(id++, std::fmod(x + spec.lx, spec.lx), std::fmod(y + spec.ly, spec.ly), z, 0.5, 1.0, true, 2);
    }
  }
  const std::vector<double> diameters = polydisperseDiameters(spec.mobile, spec.sigma, rng);
  const double spacing = 1.1 * (1.0 + spec.sigma);
  const int perX = std::max(1, static_cast<int>(std::floor(spec.lx / spacing)));
  const int perY = std::max(1, static_cast<int>(std::floor(spec.ly / spacing)));
  for (std::size_t k = 0; k < spec.mobile; ++k) {
    const int layer = static_cast<int>(k / (perX * perY));
    const int inLayer = static_cast<int>(k % (perX * perY));
    const double x = (inLayer % perX + 0.5) * spec.lx / perX;
    const double y = (inLayer / perX + 0.5) * spec.ly / perY;
    const double z = 1.6 + spacing * (layer + 0.5);
    const double d = diameters[k];
    p.add(id++, x, y, z, d / 2.0, d * d * d, false, 1);
    p.vx.back() = 0.1 * unit(rng);
    p.vy.back() = 0.1 * unit(rng);
    p.vz.back() = 0.1 * unit(rng);
  }
  return p;
}

Particles makeDensePeriodicPacking(int perSide, double spacing, double jitter, double speed, std::uint64_t seed,
                                   Box& box) {
  box.lx = box.ly = box.lz = perSide * spacing;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, speed);
  Particles p;
  std::int64_t id = 1;
  for (int i = 0; i < perSide; ++i) {
    for (int j = 0; j < perSide; ++j) {
      for (int k = 0; k < perSide; ++k) {
        auto wrap = [&](double v) { return std::fmod(v + box.lx, box.lx); };
        p.add(id++, wrap((i + 0.5 + jitter * unit(rng)) * spacing), wrap((j + 0.5 + jitter * unit(rng)) * spacing),
              wrap((k + 0.5 + jitter * unit(rng)) * spacing), 0.5, 1.0, false, 1);
        p.vx.back() = gauss(rng);
        p.vy.back() = gauss(rng);
        p.vz.back() = gauss(rng);
        p.wx.back() = gauss(rng);
        p.wy.back() = gauss(rng);
        p.wz.back() = gauss(rng);
      }
    }
  }
  // Zero total momentum.
  const double n = static_cast<double>(p.size());
  double mx = 0, my = 0, mz = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mx += p.vx[i];
    my += p.vy[i];
    mz += p.vz[i];
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] -= mx / n;
    p.vy[i] -= my / n;
    p.vz[i] -= mz / n;
  }
  return p;
}

}  // namespace booming::core

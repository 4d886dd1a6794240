#include "core/particles.hpp"

#include <algorithm>

namespace booming::core {

namespace {

template <typename Values, typename Scratch>
void permuteArray(Values& values, const std::vector<std::uint32_t>& order, Scratch& scratch, int threads) {
  using T = typename Values::value_type;
  static_assert(sizeof(T) <= sizeof(typename Scratch::value_type));
  const std::int64_t n = static_cast<std::int64_t>(values.size());
  scratch.resize(values.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t k = 0; k < n; ++k) {
    scratch[k] = static_cast<typename Scratch::value_type>(values[order[k]]);
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::int64_t k = 0; k < n; ++k) {
    values[k] = static_cast<T>(scratch[k]);
  }
}

}  // namespace

void Particles::add(std::int64_t grainId, double px, double py, double pz, double grainRadius,
                    double grainMass, bool isFixed, std::uint8_t grainType) {
  id.push_back(grainId);
  type.push_back(grainType);
  fixed.push_back(isFixed ? 1 : 0);
  x.push_back(px);
  y.push_back(py);
  z.push_back(pz);
  for (auto* v : {&vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz}) {
    v->push_back(0.0);
  }
  radius.push_back(grainRadius);
  mass.push_back(grainMass);
}

void Particles::reserve(std::size_t n) {
  id.reserve(n);
  type.reserve(n);
  fixed.reserve(n);
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius, &mass}) {
    v->reserve(n);
  }
}

void Particles::clear() {
  id.clear();
  type.clear();
  fixed.clear();
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius, &mass}) {
    v->clear();
  }
}

void Particles::permute(const std::vector<std::uint32_t>& order, Column<double>& scratch, int threads) {
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz, &radius, &mass}) {
    permuteArray(*v, order, scratch, threads);
  }
  // Integer arrays go through an integer scratch so that 64-bit ids survive exactly.
  std::vector<std::int64_t> integerScratch;
  permuteArray(id, order, integerScratch, threads);
  permuteArray(type, order, integerScratch, threads);
  permuteArray(fixed, order, integerScratch, threads);
}

}  // namespace booming::core

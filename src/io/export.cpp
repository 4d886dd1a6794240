#include "io/export.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <numeric>

namespace booming::io {

namespace fs = std::filesystem;

namespace {

std::vector<std::size_t> idOrder(const core::Particles& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  return order;
}

}  // namespace

std::pair<double, double> openZExtent(const core::Particles& p) {
  double lo = 0.0;
  double hi = 1.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    lo = std::min(lo, p.z[i] - p.radius[i]);
    hi = std::max(hi, p.z[i] + p.radius[i] + 1.0);
  }
  return {lo, hi};
}

void writeLammpsDump(const fs::path& path, const core::Particles& p, const core::Box& box, std::int64_t step,
                     double zlo, double zhi) {
  const fs::path temporary = path.string() + ".tmp";
  {
    auto out = fmt::output_file(temporary.string());
    out.print("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n", step, p.size());
    out.print("ITEM: BOX BOUNDS pp pp {}\n0 {:.17g}\n0 {:.17g}\n{:.17g} {:.17g}\n", box.periodicZ() ? "pp" : "ff",
              box.lx, box.ly, box.periodicZ() ? 0.0 : zlo, box.periodicZ() ? box.lz : zhi);
    out.print("ITEM: ATOMS id type radius mass x y z vx vy vz omegax omegay omegaz\n");
    for (std::size_t i : idOrder(p)) {
      out.print("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n",
                p.id[i], static_cast<int>(p.type[i]), p.radius[i], p.mass[i], p.x[i], p.y[i], p.z[i], p.vx[i],
                p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i]);
    }
  }
  fs::rename(temporary, path);
}

void writeExtxyz(const fs::path& path, const core::Particles& p, const core::Box& box, double time, double zlo,
                 double zhi) {
  const fs::path temporary = path.string() + ".tmp";
  {
    auto out = fmt::output_file(temporary.string());
    const double lz = box.periodicZ() ? box.lz : zhi - zlo;
    out.print("{}\n", p.size());
    out.print("Lattice=\"{:.17g} 0 0 0 {:.17g} 0 0 0 {:.17g}\" Origin=\"0 0 {:.17g}\" "
              "Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1:fixed:I:1:id:I:1 pbc=\"T T {}\" Time={:.17g} "
              "units=\"d sqrt(d/g) m\"\n",
              box.lx, box.ly, lz, box.periodicZ() ? 0.0 : zlo, box.periodicZ() ? "T" : "F", time);
    for (std::size_t i : idOrder(p)) {
      out.print("{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} {}\n", p.fixed[i] ? "B" : "M", p.x[i],
                p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], p.radius[i], static_cast<int>(p.fixed[i]), p.id[i]);
    }
  }
  fs::rename(temporary, path);
}

}  // namespace booming::io

#include "occlusion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "sphere_renderer.hpp"

namespace booming::render {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

namespace {

// A sphere's image-space bounds, pixels.
struct PixelBox {
  float x0, x1, y0, y1;
};

// The image-space bounds of the sphere at view-space centre c, radius r: the quad the vertex shader draws
// (normal to the line of sight, half-size s at the centre), plus a pixel; none when a corner is behind the eye.
std::optional<PixelBox> imageBounds(const Eigen::Vector3f& c, float r, float px, float py, float w, float h) {
  // Pixel (x, y) of a view-space point at eye depth z > 0 (x right, y up).
  const auto toPixel = [&](const Eigen::Vector3f& p) {
    const float z = -p.z();
    return Eigen::Vector2f((px * p.x() / z + 1.0f) * 0.5f * w, (py * p.y() / z + 1.0f) * 0.5f * h);
  };
  const Eigen::Vector3f wdir = c.normalized();
  const Eigen::Vector3f u = wdir.cross(std::abs(wdir.y()) < 0.99f ? Eigen::Vector3f::UnitY()
                                                                  : Eigen::Vector3f::UnitX()).normalized();
  const Eigen::Vector3f v = u.cross(wdir);
  const float l2 = c.squaredNorm();
  const float half = 1.02f * r * std::sqrt(l2 / std::max(l2 - r * r, 1e-6f));
  PixelBox b{kInf, -kInf, kInf, -kInf};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3f corner = c + ((k & 1 ? 1.0f : -1.0f) * u + (k & 2 ? 1.0f : -1.0f) * v) * half;
    if (-corner.z() <= 0.0f) return std::nullopt;
    const Eigen::Vector2f p = toPixel(corner);
    b.x0 = std::min(b.x0, p.x()); b.x1 = std::max(b.x1, p.x());
    b.y0 = std::min(b.y0, p.y()); b.y1 = std::max(b.y1, p.y());
  }
  b.x0 -= 1.0f; b.y0 -= 1.0f; b.x1 += 1.0f; b.y1 += 1.0f;
  return b;
}

}  // namespace

void OcclusionCuller::sortFrontToBack(const SphereBatch& spheres, const Eigen::Matrix4f& view, float py, float h) {
  // Front to back by nearest point; spheres that reach the near plane stay (and occlude nothing).
  const std::size_t n = spheres.size();
  m_centres.resize(n);
  m_near.resize(n);
  std::vector<float> radiusPixels;
  radiusPixels.reserve(std::min<std::size_t>(n, 4096));
  std::size_t inFront = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector4f c = view * Eigen::Vector4f(spheres.xyzr[4 * i], spheres.xyzr[4 * i + 1],
                                                     spheres.xyzr[4 * i + 2], 1.0f);
    m_centres[i] = c.head<3>();
    const float r = spheres.xyzr[4 * i + 3];
    m_near[i] = -c.z() - r;
    if (m_near[i] > 0.0f) ++inFront;
    if (radiusPixels.size() < radiusPixels.capacity() && i % std::max<std::size_t>(1, n / 4096) == 0) {
      radiusPixels.push_back(0.5f * h * py * r / -c.z());
    }
  }
  const auto nearer = [](const Projected& a, const Projected& b) { return a.nearDepth < b.nearDepth; };
  // A video's frames follow each other closely: the last frame's order, with the new depths, is nearly sorted, and
  // an insertion sort puts it right in about one pass. Otherwise (the first frame, other spheres in front, or too
  // many moves) a full sort. Either way the spheres end up nearest first (ties in either order: the culling is
  // conservative, so the image does not depend on it).
  bool reuse = m_order.size() == inFront && m_orderOf == n;
  if (reuse) {
    for (Projected& s : m_order) {
      s.nearDepth = m_near[s.index];
      if (!(s.nearDepth > 0.0f)) reuse = false;
    }
  }
  std::size_t moves = 0;
  if (reuse) {
    for (std::size_t k = 1; k < m_order.size() && moves <= 8 * n; ++k) {
      const Projected s = m_order[k];
      std::size_t j = k;
      for (; j > 0 && nearer(s, m_order[j - 1]); --j) m_order[j] = m_order[j - 1];
      m_order[j] = s;
      moves += k - j;
    }
  }
  if (!reuse || moves > 8 * n) {
    m_order.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (m_near[i] > 0.0f) m_order.push_back({m_near[i], static_cast<std::uint32_t>(i)});
    }
    std::sort(m_order.begin(), m_order.end(), nearer);
  }
  m_orderOf = n;
  // Cells of about a third of a typical sphere's radius: small enough that the cells inside a sphere's
  // outline cover most of it, large enough that the test costs little beside the drawing.
  if (!radiusPixels.empty()) {
    std::nth_element(radiusPixels.begin(), radiusPixels.begin() + radiusPixels.size() / 2, radiusPixels.end());
    m_cell = std::clamp(static_cast<int>(radiusPixels[radiusPixels.size() / 2] / 3.0f), 1, 16);
  }
}

bool OcclusionCuller::covered(const CellRange& cells, int cw, float limit) const {
  for (int j = cells.j0; j <= cells.j1; ++j) {
    const float* row = &m_depth[static_cast<std::size_t>(j) * cw];
    for (int i = cells.i0; i <= cells.i1; ++i) {
      if (!(row[i] < limit)) return false;
    }
  }
  return true;
}

void OcclusionCuller::occlude(const Eigen::Vector3f& c, float r, const CellRange& cells, int cw, float px, float py,
                              float w, float h) {
  // The front-surface depth at each cell corner (exact ray-sphere hits, +inf on a miss); a cell whose four
  // corners all hit takes the largest of them.
  const int nx = cells.i1 - cells.i0 + 2, ny = cells.j1 - cells.j0 + 2;
  m_corners.resize(static_cast<std::size_t>(nx) * ny);
  const float cc = c.squaredNorm() - r * r;
  for (int j = 0; j < ny; ++j) {
    const float ndcY = 2.0f * static_cast<float>((cells.j0 + j) * m_cell) / h - 1.0f;
    for (int i = 0; i < nx; ++i) {
      const float ndcX = 2.0f * static_cast<float>((cells.i0 + i) * m_cell) / w - 1.0f;
      const Eigen::Vector3f d(ndcX / px, ndcY / py, -1.0f);  // ray whose point at parameter t has eye depth t
      const float a = d.squaredNorm(), b = d.dot(c);
      const float disc = b * b - a * cc;
      m_corners[static_cast<std::size_t>(j) * nx + i] = disc < 0.0f ? kInf : (b - std::sqrt(disc)) / a;
    }
  }
  for (int j = 0; j + 1 < ny; ++j) {
    float* row = &m_depth[static_cast<std::size_t>(cells.j0 + j) * cw];
    const float* lo = &m_corners[static_cast<std::size_t>(j) * nx];
    const float* hi = lo + nx;
    for (int i = 0; i + 1 < nx; ++i) {
      const float far = std::max(std::max(lo[i], lo[i + 1]), std::max(hi[i], hi[i + 1]));
      row[cells.i0 + i] = std::min(row[cells.i0 + i], far * (1.0f + 1e-5f));
    }
  }
}

std::size_t OcclusionCuller::cull(const SphereBatch& spheres, const Eigen::Matrix4f& view, const Eigen::Matrix4f& proj,
                                  int width, int height, std::vector<std::uint8_t>& visible) {
  const std::size_t n = spheres.size();
  visible.assign(n, 1);
  if (n == 0 || width <= 0 || height <= 0) return n;
  const float px = proj(0, 0), py = proj(1, 1);
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  sortFrontToBack(spheres, view, py, h);
  const int cw = (width + m_cell - 1) / m_cell, ch = (height + m_cell - 1) / m_cell;
  m_depth.assign(static_cast<std::size_t>(cw) * ch, kInf);

  std::size_t kept = n - m_order.size();
  for (const Projected& s : m_order) {
    const Eigen::Vector3f& c = m_centres[s.index];
    const float r = spheres.xyzr[4 * s.index + 3];
    const std::optional<PixelBox> b = imageBounds(c, r, px, py, w, h);
    if (!b) {  // a corner behind the eye: keep it, occlude nothing
      ++kept;
      continue;
    }
    if (b->x1 < 0.0f || b->y1 < 0.0f || b->x0 >= w || b->y0 >= h) {  // outside the image
      visible[s.index] = 0;
      continue;
    }
    const CellRange cells{std::max(0, static_cast<int>(b->x0) / m_cell), std::min(cw - 1, static_cast<int>(b->x1) / m_cell),
                          std::max(0, static_cast<int>(b->y0) / m_cell), std::min(ch - 1, static_cast<int>(b->y1) / m_cell)};
    // Hidden if every cell under it holds a surface nearer than its nearest point (with a relative margin
    // for the float rounding of the GPU's depth against ours).
    if (covered(cells, cw, s.nearDepth * (1.0f - 1e-4f))) {
      visible[s.index] = 0;
      continue;
    }
    ++kept;
    occlude(c, r, cells, cw, px, py, w, h);  // as an occluder
  }
  return kept;
}

void OcclusionCuller::keptNearestFirst(const std::vector<std::uint8_t>& visible, std::vector<std::uint32_t>& out) const {
  out.clear();
  for (const Projected& s : m_order) {
    if (visible[s.index]) out.push_back(s.index);
  }
  for (std::size_t i = 0; i < visible.size(); ++i) {
    if (visible[i] && !(m_near[i] > 0.0f)) out.push_back(static_cast<std::uint32_t>(i));
  }
}

}  // namespace booming::render

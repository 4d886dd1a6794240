#include "occlusion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sphere_renderer.hpp"

namespace booming::render {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

}  // namespace

std::size_t OcclusionCuller::cull(const SphereBatch& spheres, const Eigen::Matrix4f& view, const Eigen::Matrix4f& proj,
                                  int width, int height, std::vector<std::uint8_t>& visible) {
  const std::size_t n = spheres.size();
  visible.assign(n, 1);
  if (n == 0 || width <= 0 || height <= 0) return n;
  const float px = proj(0, 0), py = proj(1, 1);
  const float w = static_cast<float>(width), h = static_cast<float>(height);
  // Pixel (x, y) of a view-space point at eye depth z > 0 (x right, y up).
  const auto toPixel = [&](const Eigen::Vector3f& p) {
    const float z = -p.z();
    return Eigen::Vector2f((px * p.x() / z + 1.0f) * 0.5f * w, (py * p.y() / z + 1.0f) * 0.5f * h);
  };

  // Front to back by nearest point; spheres that reach the near plane stay (and occlude nothing).
  m_order.clear();
  m_centres.resize(n);
  std::vector<float> radiusPixels;
  radiusPixels.reserve(std::min<std::size_t>(n, 4096));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector4f c = view * Eigen::Vector4f(spheres.xyzr[4 * i], spheres.xyzr[4 * i + 1],
                                                     spheres.xyzr[4 * i + 2], 1.0f);
    m_centres[i] = c.head<3>();
    const float r = spheres.xyzr[4 * i + 3];
    const float nearDepth = -c.z() - r;
    if (nearDepth <= 0.0f) continue;
    m_order.push_back({nearDepth, static_cast<std::uint32_t>(i)});
    if (radiusPixels.size() < radiusPixels.capacity() && i % std::max<std::size_t>(1, n / 4096) == 0) {
      radiusPixels.push_back(0.5f * h * py * r / -c.z());
    }
  }
  std::sort(m_order.begin(), m_order.end(), [](const Projected& a, const Projected& b) {
    return a.nearDepth < b.nearDepth;
  });
  // Cells of about a third of a typical sphere's radius: small enough that the cells inside a sphere's
  // outline cover most of it, large enough that the test costs little beside the drawing.
  if (!radiusPixels.empty()) {
    std::nth_element(radiusPixels.begin(), radiusPixels.begin() + radiusPixels.size() / 2, radiusPixels.end());
    m_cell = std::clamp(static_cast<int>(radiusPixels[radiusPixels.size() / 2] / 3.0f), 1, 16);
  }
  const int cw = (width + m_cell - 1) / m_cell, ch = (height + m_cell - 1) / m_cell;
  m_depth.assign(static_cast<std::size_t>(cw) * ch, kInf);

  std::size_t kept = n - m_order.size();
  for (const Projected& s : m_order) {
    const Eigen::Vector3f& c = m_centres[s.index];
    const float r = spheres.xyzr[4 * s.index + 3];
    // The image-space bounds of the sphere: the quad the vertex shader draws (normal to the line of sight,
    // half-size s at the centre), plus a pixel.
    const Eigen::Vector3f wdir = c.normalized();
    const Eigen::Vector3f u = wdir.cross(std::abs(wdir.y()) < 0.99f ? Eigen::Vector3f::UnitY()
                                                                    : Eigen::Vector3f::UnitX()).normalized();
    const Eigen::Vector3f v = u.cross(wdir);
    const float l2 = c.squaredNorm();
    const float half = 1.02f * r * std::sqrt(l2 / std::max(l2 - r * r, 1e-6f));
    float x0 = kInf, x1 = -kInf, y0 = kInf, y1 = -kInf;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3f corner = c + ((k & 1 ? 1.0f : -1.0f) * u + (k & 2 ? 1.0f : -1.0f) * v) * half;
      if (-corner.z() <= 0.0f) { x0 = -kInf; break; }
      const Eigen::Vector2f p = toPixel(corner);
      x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
    }
    if (x0 == -kInf) {  // a corner behind the eye: keep it, occlude nothing
      ++kept;
      continue;
    }
    x0 -= 1.0f; y0 -= 1.0f; x1 += 1.0f; y1 += 1.0f;
    if (x1 < 0.0f || y1 < 0.0f || x0 >= w || y0 >= h) {  // outside the image
      visible[s.index] = 0;
      continue;
    }
    const int i0 = std::max(0, static_cast<int>(x0) / m_cell), i1 = std::min(cw - 1, static_cast<int>(x1) / m_cell);
    const int j0 = std::max(0, static_cast<int>(y0) / m_cell), j1 = std::min(ch - 1, static_cast<int>(y1) / m_cell);

    // Hidden if every cell under it holds a surface nearer than its nearest point (with a relative margin
    // for the float rounding of the GPU's depth against ours).
    const float limit = s.nearDepth * (1.0f - 1e-4f);
    bool hidden = true;
    for (int j = j0; j <= j1 && hidden; ++j) {
      const float* row = &m_depth[static_cast<std::size_t>(j) * cw];
      for (int i = i0; i <= i1; ++i) {
        if (!(row[i] < limit)) { hidden = false; break; }
      }
    }
    if (hidden) {
      visible[s.index] = 0;
      continue;
    }
    ++kept;

    // As an occluder: the front-surface depth at each cell corner (exact ray-sphere hits, +inf on a miss);
    // a cell whose four corners all hit takes the largest of them.
    const int nx = i1 - i0 + 2, ny = j1 - j0 + 2;
    m_corners.resize(static_cast<std::size_t>(nx) * ny);
    const float cc = l2 - r * r;
    for (int j = 0; j < ny; ++j) {
      const float ndcY = 2.0f * static_cast<float>((j0 + j) * m_cell) / h - 1.0f;
      for (int i = 0; i < nx; ++i) {
        const float ndcX = 2.0f * static_cast<float>((i0 + i) * m_cell) / w - 1.0f;
        const Eigen::Vector3f d(ndcX / px, ndcY / py, -1.0f);  // ray whose point at parameter t has eye depth t
        const float a = d.squaredNorm(), b = d.dot(c);
        const float disc = b * b - a * cc;
        m_corners[static_cast<std::size_t>(j) * nx + i] = disc < 0.0f ? kInf : (b - std::sqrt(disc)) / a;
      }
    }
    for (int j = 0; j + 1 < ny; ++j) {
      float* row = &m_depth[static_cast<std::size_t>(j0 + j) * cw];
      const float* lo = &m_corners[static_cast<std::size_t>(j) * nx];
      const float* hi = lo + nx;
      for (int i = 0; i + 1 < nx; ++i) {
        const float far = std::max(std::max(lo[i], lo[i + 1]), std::max(hi[i], hi[i + 1]));
        row[i0 + i] = std::min(row[i0 + i], far * (1.0f + 1e-5f));
      }
    }
  }
  return kept;
}

}  // namespace booming::render

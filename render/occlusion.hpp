#pragma once
// Occlusion culling of spheres on the CPU, before they reach llvmpipe. The impostor shader writes
// gl_FragDepth, which turns off the rasteriser's early depth test, so every fragment of every quad is shaded
// even when it loses: in a bed seen from outside, nine grains in ten are hidden behind the surface layers.
// The culler rasterises the spheres front to back into a coarse depth buffer (one cell per f x f pixels)
// and drops a sphere when every cell under its outline already holds a surface nearer than the sphere's
// nearest point. It is conservative: a cell stores the farthest front-surface depth of an occluder over the
// whole cell (the front-surface depth is quasi-convex in the image, so its maximum over a cell is at a
// corner), so a dropped sphere would have lost the depth test at every pixel and the image is unchanged.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace booming::render {

struct SphereBatch;

class OcclusionCuller {
 public:
  // Marks in `visible` (size spheres.size()) the spheres that may show in a width x height image through
  // view and proj (camera looking along -z, perspective). Returns the number of spheres kept.
  std::size_t cull(const SphereBatch& spheres, const Eigen::Matrix4f& view, const Eigen::Matrix4f& proj, int width,
                   int height, std::vector<std::uint8_t>& visible);
  // The spheres the last cull kept, nearest first (those reaching behind the eye last): the order to draw them in,
  // so that the rasteriser's early depth test drops what the nearer ones hide.
  void keptNearestFirst(const std::vector<std::uint8_t>& visible, std::vector<std::uint32_t>& out) const;

 private:
  struct Projected {
    float nearDepth;  // eye depth of the sphere's nearest point, d
    std::uint32_t index;
  };
  struct CellRange {
    int i0, i1, j0, j1;  // the cells under a sphere, inclusive
  };
  // m_order: the spheres in front of the eye, nearest first; m_centres in view space; m_cell from a typical
  // sphere's radius in pixels (py: proj(1, 1), h: the image's height).
  void sortFrontToBack(const SphereBatch& spheres, const Eigen::Matrix4f& view, float py, float h);
  // Whether every cell of `cells` holds a surface nearer than `limit` (cw: cells per row).
  bool covered(const CellRange& cells, int cw, float limit) const;
  // Draws the sphere (view-space centre c, radius r) into the cells' depths as an occluder.
  void occlude(const Eigen::Vector3f& c, float r, const CellRange& cells, int cw, float px, float py, float w, float h);
  std::vector<Projected> m_order;  // kept from frame to frame (a nearly sorted start for the next)
  std::size_t m_orderOf = 0;       // the batch size m_order was made for
  std::vector<float> m_near;       // each sphere's eye depth of its nearest point, d
  std::vector<float> m_depth;    // coarse depth buffer: eye depth, d (+inf where nothing is drawn yet)
  std::vector<float> m_corners;  // a sphere's surface depth at the corners of its cells (scratch)
  std::vector<Eigen::Vector3f> m_centres;
  int m_cell = 4;
};

}  // namespace booming::render

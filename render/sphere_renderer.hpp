#pragma once
// Spheres as ray-cast impostors (one camera-facing quad per sphere, the exact hit and depth computed per
// pixel), shaded with a light, a rim darkening that separates touching spheres (an ambient-occlusion-like
// depth cue) and optional outlines; plus the periodic cell's edges. Needs a current OffscreenContext.

#include <array>
#include <cstdint>
#include <vector>

#include "camera.hpp"
#include "occlusion.hpp"

namespace booming::render {

struct SphereBatch {
  std::vector<float> xyzr;          // centre x, y, z and radius per sphere, d
  std::vector<std::uint8_t> rgba;   // colour per sphere
  std::size_t size() const { return xyzr.size() / 4; }
};

struct RenderStyle {
  std::array<float, 3> background{0.10f, 0.11f, 0.13f};
  float outline = 0.18f;    // outline where the surface is within this of grazing (0: none)
  bool cull = true;         // drop spheres hidden behind others before drawing (same image, see occlusion.hpp)
  bool cellEdges = true;
  std::array<float, 3> edgeColour{0.75f, 0.75f, 0.75f};
};

class SphereRenderer {
 public:
  SphereRenderer();
  ~SphereRenderer();
  SphereRenderer(const SphereRenderer&) = delete;
  SphereRenderer& operator=(const SphereRenderer&) = delete;

  // Clears and draws the spheres (and the cell [0,lx] x [0,ly] x [0,height] when style.cellEdges) into
  // the current framebuffer of width x height pixels.
  // viewportX > 0 draws into the columns [viewportX, viewportX + width) of a wider framebuffer.
  void render(const SphereBatch& spheres, const Camera& camera, int width, int height, const RenderStyle& style,
              float lx = 0.0f, float ly = 0.0f, float cellHeight = 0.0f, int viewportX = 0);
  // Spheres drawn by the last render (after culling).
  std::size_t drawn() const { return m_drawn; }

 private:
  unsigned m_sphereProgram = 0;
  unsigned m_lineProgram = 0;
  unsigned m_vao = 0;
  unsigned m_sphereBuffer = 0;
  unsigned m_colourBuffer = 0;
  unsigned m_lineVao = 0;
  unsigned m_lineBuffer = 0;
  OcclusionCuller m_culler;
  std::vector<std::uint8_t> m_visible;
  std::vector<std::uint32_t> m_keptOrder;
  SphereBatch m_kept;
  std::size_t m_drawn = 0;
};

}  // namespace booming::render

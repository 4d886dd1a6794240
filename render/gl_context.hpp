#pragma once
// An offscreen OpenGL 4.5 core context on OSMesa (Mesa's llvmpipe: CPU rendering, no display, no GPU).
// libOSMesa exports the GL entry points itself: nothing links libGL.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace booming::render {

struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class OffscreenContext {
 public:
  // Creates the context and its RGBA8 colour buffer (with a 24-bit depth buffer) of width x height pixels
  // and makes it current on this thread. Throws RenderError naming what failed.
  OffscreenContext(int width, int height);
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  int width() const { return m_width; }
  int height() const { return m_height; }
  // The colour buffer after glFinish, RGBA, rows from the top of the image down.
  void readPixels(std::vector<std::uint8_t>& rgba) const;
  // The GL renderer and version strings (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)", "4.5 (Core Profile)").
  std::string description() const;

 private:
  void* m_context = nullptr;  // OSMesaContext
  std::vector<std::uint8_t> m_buffer;
  int m_width;
  int m_height;
};

// Throws RenderError with `what` and the GL error code if glGetError reports one.
void checkGl(const char* what);

}  // namespace booming::render

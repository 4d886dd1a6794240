#include "gl_context.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/glcorearb.h>

#include <cstring>

namespace booming::render {

OffscreenContext::OffscreenContext(int width, int height) : m_width(width), m_height(height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    throw RenderError("the image size must be between 1x1 and 16384x16384 pixels, not " + std::to_string(width) +
                      "x" + std::to_string(height));
  }
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 4,
                            OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context) {
    throw RenderError("OSMesa: creating an OpenGL 4.5 core context failed (is Mesa's libosmesa6 installed? "
                      "run scripts/setup)");
  }
  m_context = context;
  m_buffer.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  if (!OSMesaMakeCurrent(context, m_buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(context);
    m_context = nullptr;
    throw RenderError("OSMesa: binding the " + std::to_string(width) + "x" + std::to_string(height) +
                      " colour buffer failed");
  }
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the top of the image
}

OffscreenContext::~OffscreenContext() {
  if (m_context) OSMesaDestroyContext(static_cast<OSMesaContext>(m_context));
}

void OffscreenContext::readPixels(std::vector<std::uint8_t>& rgba) const {
  glFinish();
  rgba.assign(m_buffer.begin(), m_buffer.end());
}

std::string OffscreenContext::description() const {
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(renderer ? renderer : "?") + ", OpenGL " + (version ? version : "?");
}

void checkGl(const char* what) {
  const GLenum error = glGetError();
  if (error != GL_NO_ERROR) throw RenderError(std::string("OpenGL: ") + what + " failed (error 0x" +
                                              [&] { char b[16]; std::snprintf(b, sizeof b, "%04x", error); return std::string(b); }() + ")");
}

}  // namespace booming::render

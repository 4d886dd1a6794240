// Force-included into Debian's imgui_impl_opengl3.cpp (built with IMGUI_IMPL_OPENGL_LOADER_CUSTOM): the GL
// entry points come straight from libOSMesa.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glcorearb.h>

// The one translation unit holding glad's implementation (header-only mode).
#define GLAD_GL_IMPLEMENTATION
#include <glad/gl.h>

#include "ratchet/draw/gl_loader.h"

namespace ratchet::draw {

int load_gl(GetProcAddress get_proc_address) {
  if (!get_proc_address) return 0;
  const int version = gladLoadGL(reinterpret_cast<GLADloadfunc>(get_proc_address));
  if (version == 0 || !GLAD_GL_VERSION_3_3) return 0;
  return GLAD_VERSION_MAJOR(version) * 10 + GLAD_VERSION_MINOR(version);
}

const char* gl_version_string() {
  const GLubyte* s = glGetString ? glGetString(GL_VERSION) : nullptr;
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

const char* gl_renderer_string() {
  const GLubyte* s = glGetString ? glGetString(GL_RENDERER) : nullptr;
  return s ? reinterpret_cast<const char*>(s) : "unknown";
}

}  // namespace ratchet::draw

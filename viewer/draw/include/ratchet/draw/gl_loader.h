// The GL entry points of the renderer come from a glad loader filled from a
// getProcAddress the caller provides (glfwGetProcAddress, OSMesaGetProcAddress),
// never from a linked libGL: the same code then runs in the window and headless.
#pragma once

namespace ratchet::draw {

using GlProc = void (*)();
using GetProcAddress = GlProc (*)(const char* name);

// Loads GL 3.3 core for the context current on this thread. Returns the
// context's version as major * 10 + minor, 0 when the context cannot do 3.3.
int load_gl(GetProcAddress get_proc_address);

// "4.5 (Core Profile) Mesa 22.3.6" and the like, for messages.
const char* gl_version_string();
const char* gl_renderer_string();

}  // namespace ratchet::draw

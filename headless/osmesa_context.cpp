#include "osmesa_context.h"

#include <dlfcn.h>

// GL/osmesa.h pulls in the system GL/gl.h for its types and constants; this
// file makes no GL call of its own and never sees glad's header.
#include <GL/osmesa.h>

#include <cstdlib>
#include <cstring>
#include <mutex>

namespace ratchet {

namespace {

struct OsmesaApi {
  void* lib = nullptr;
  decltype(&OSMesaCreateContextAttribs) create = nullptr;
  decltype(&OSMesaMakeCurrent) make_current = nullptr;
  decltype(&OSMesaDestroyContext) destroy = nullptr;
  decltype(&OSMesaGetProcAddress) get_proc = nullptr;
  std::string error;
};

const OsmesaApi& api() {
  static OsmesaApi a;
  static std::once_flag once;
  std::call_once(once, [] {
    const char* env = std::getenv("RATCHET_OSMESA_LIBRARY");
    const std::string name = env && *env ? env : "libOSMesa.so.8";
    a.lib = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!a.lib) {
      const char* why = dlerror();
      a.error = "OSMesa is not available: cannot load " + name + " (" + (why ? why : "unknown error") +
                "). Install it with `apt-get install libosmesa6` (Debian/Ubuntu) to render without a display.";
      return;
    }
    auto sym = [&](const char* n) {
      void* p = dlsym(a.lib, n);
      if (!p && a.error.empty()) a.error = "OSMesa library " + name + " lacks " + n + " (Mesa older than 11.2?)";
      return p;
    };
    a.create = reinterpret_cast<decltype(a.create)>(sym("OSMesaCreateContextAttribs"));
    a.make_current = reinterpret_cast<decltype(a.make_current)>(sym("OSMesaMakeCurrent"));
    a.destroy = reinterpret_cast<decltype(a.destroy)>(sym("OSMesaDestroyContext"));
    a.get_proc = reinterpret_cast<decltype(a.get_proc)>(sym("OSMesaGetProcAddress"));
  });
  return a;
}

draw::GlProc get_proc_trampoline(const char* name) {
  return reinterpret_cast<draw::GlProc>(api().get_proc(name));
}

}  // namespace

struct OsmesaContext::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;
};

draw::GetProcAddress OsmesaContext::proc_address() { return &get_proc_trampoline; }

OsmesaContext::OsmesaContext(int width, int height) : impl_(std::make_unique<Impl>()), w_(width), h_(height) {
  if (width < kMinSide || height < kMinSide || width > kMaxSide || height > kMaxSide)
    throw std::invalid_argument("image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " is out of range: each side must be between " + std::to_string(kMinSide) + " and " +
                                std::to_string(kMaxSide) + " pixels");
  const OsmesaApi& a = api();
  if (!a.error.empty()) throw OsmesaUnavailable(a.error);
  // Core 3.3 is what we ask; llvmpipe answers with 4.5 core (docs/building.md §4).
  const int attribs[] = {OSMESA_FORMAT,        OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_PROFILE,       OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  impl_->ctx = a.create(attribs, nullptr);
  if (!impl_->ctx) throw OsmesaUnavailable("OSMesa cannot create a GL 3.3 core context (is GALLIUM_DRIVER=softpipe set? "
                                           "llvmpipe is needed)");
  impl_->buffer.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4, 0);
  if (!a.make_current(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    a.destroy(impl_->ctx);
    impl_->ctx = nullptr;
    throw OsmesaUnavailable("OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" + std::to_string(height) +
                            " buffer");
  }
  gl_version_ = draw::load_gl(proc_address());
  if (gl_version_ < 33) {
    a.destroy(impl_->ctx);
    impl_->ctx = nullptr;
    throw OsmesaUnavailable("the OSMesa context does not provide OpenGL 3.3 core");
  }
}

void OsmesaContext::make_current() const {
  if (!api().make_current(impl_->ctx, impl_->buffer.data(), GL_UNSIGNED_BYTE, w_, h_))
    throw std::runtime_error("OSMesaMakeCurrent failed");
}

OsmesaContext::~OsmesaContext() {
  if (impl_ && impl_->ctx) api().destroy(impl_->ctx);
}

std::vector<std::uint8_t> OsmesaContext::read_rgb() const {
  // glFinish through the loaded pointer: the buffer is complete after it.
  using FinishFn = void (*)();
  if (auto finish = reinterpret_cast<FinishFn>(api().get_proc("glFinish"))) finish();
  const std::size_t w = static_cast<std::size_t>(w_), h = static_cast<std::size_t>(h_);
  std::vector<std::uint8_t> out(w * h * 3);
  for (std::size_t row = 0; row < h; ++row) {
    const std::uint8_t* src = impl_->buffer.data() + (h - 1 - row) * w * 4;
    std::uint8_t* dst = out.data() + row * w * 3;
    for (std::size_t x = 0; x < w; ++x) {
      dst[3 * x + 0] = src[4 * x + 0];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return out;
}

}  // namespace ratchet

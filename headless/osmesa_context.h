// An offscreen GL 3.3 core context on OSMesa (Mesa's llvmpipe in software):
// `ratchet snapshot` and the image tests render with it, no display needed.
// libOSMesa is opened at run time (dlopen), not linked: a machine without it
// still runs every other `ratchet` command and gets a clear message here, and
// no second GL provider enters the binary (docs/building.md §3). GL calls then go
// through the glad loader fed by OSMesaGetProcAddress.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ratchet/draw/gl_loader.h"

namespace ratchet {

// No OSMesa library, or it cannot give GL 3.3 core.
struct OsmesaUnavailable : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class OsmesaContext {
 public:
  // Largest side we accept: 8192^2 RGBA is 256 MB, beyond that a picture
  // is an error rather than a wish.
  static constexpr int kMaxSide = 8192;
  static constexpr int kMinSide = 16;

  // Creates the context and its RGBA8 buffer, makes it current on this thread
  // and loads GL. The library is $RATCHET_OSMESA_LIBRARY if set, else
  // libOSMesa.so.8. Throws OsmesaUnavailable or std::invalid_argument (size).
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // Makes this context current on the calling thread again (after another
  // context was made current here).
  void make_current() const;

  int width() const { return w_; }
  int height() const { return h_; }
  int gl_version() const { return gl_version_; }  // major * 10 + minor
  // The getProcAddress of this context (for a second loader, e.g. tests).
  static draw::GetProcAddress proc_address();

  // glFinish, then the picture as RGB8 rows top-down (OSMesa's buffer is
  // bottom-up, docs/building.md §7: flipped here, never with stb's global flag).
  std::vector<std::uint8_t> read_rgb() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int w_ = 0, h_ = 0, gl_version_ = 0;
};

}  // namespace ratchet

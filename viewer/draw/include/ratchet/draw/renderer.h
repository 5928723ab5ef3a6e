// The renderer: draws a Snapshot into a viewport of the current GL 3.3 core
// framebuffer. Disks are one draw call of a quad each, the circle cut in
// the fragment shader (docs/building.md §10: ~30 ms for 10,000 disks at 1024^2 on
// llvmpipe, 5-8x faster than ImDrawList circles); contacts, arrows and walls
// are one draw call of line-segment quads. The quads are expanded on the CPU
// into one indexed triangle list per layer rather than instanced (cheaper on
// llvmpipe, see renderer.cpp). The renderer keeps GL objects and its vertex
// arrays only, no copy of the model: everything comes from the Snapshot of the call.
#pragma once

#include <memory>

#include "ratchet/draw/draw_params.h"
#include "ratchet/draw/geometry.h"
#include "ratchet/draw/ratchet_layer.h"
#include "ratchet/draw/view.h"
#include "ratchet/snapshot.h"

namespace ratchet::draw {

// What one draw used, for legends and captions.
struct DrawResult {
  ColorScale scale;
  VortexField vortex;  // ux/uy left empty; valid, magnification, clip_length, clipped filled
  double force_ref = 0.0;
  EmbeddedArrows embedded;  // segments left empty
  RatchetArrows ratchet;    // segments left empty
  std::shared_ptr<const VortexCells> cells;  // vortex view: what was shaded and outlined
  double omega_max = 0.0;                    // the shading's range, +-
  int disks = 0, segments = 0;
};

// Clears the whole framebuffer (fb_w x fb_h) to `c`, opaque.
void clear_framebuffer(const Rgba& c, int fb_w, int fb_h);

class Renderer {
 public:
  // Needs a current context with GL loaded (load_gl); compiles the shaders.
  // Throws std::runtime_error with the compiler log on failure.
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws into view's viewport of a framebuffer of fb_w x fb_h pixels, scissored
  // to it. Leaves blending on and the viewport at the full framebuffer.
  DrawResult draw(const Snapshot& s, const DrawParams& p, const ViewTransform& view, int fb_w, int fb_h);

  // Lower level, for callers with their own instance arrays (one quad each).
  void draw_disks(const std::vector<DiskInstance>& disks, const DrawParams& p, const ViewTransform& view, int fb_w,
                  int fb_h);
  void draw_segments(const std::vector<SegmentInstance>& segments, const ViewTransform& view, int fb_w, int fb_h);

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
};

}  // namespace ratchet::draw

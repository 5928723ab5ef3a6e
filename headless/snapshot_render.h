// Offscreen pictures of a run: the scene views (disks, force chains, vortex
// field), the stress-strain loop, and a dashboard of everything, rendered by
// the one renderer (ratchet_draw) and ImGui on an OSMesa context, as RGB8.
// `ratchet snapshot` and the image tests use this; no display is involved.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ratchet/draw/draw_params.h"
#include "ratchet/draw/plots.h"
#include "ratchet/draw/png.h"
#include "ratchet/draw/renderer.h"
#include "ratchet/draw/view.h"
#include "ratchet/records.h"
#include "ratchet/snapshot.h"

namespace ratchet {

// Scene views (disks; contacts: force chains; embedded: the paper's contact
// picture; vortex: the non-affine displacement field; ratchet: the ratchet
// contacts, docs/model.md §8.10), single plots, and a
// dashboard of the scene beside every plot.
enum class SnapshotView { disks, contacts, embedded, vortex, ratchet, loop, gamma_p, sliding, mr_zeta, energy, dashboard };
const std::vector<SnapshotView>& all_views();
const char* to_string(SnapshotView v);
bool parse_view(const std::string& s, SnapshotView& out);
std::string view_names(const char* sep = ", ");  // "disks, contacts, ..." for help and error messages

// What a view needs the run to record: the per-cycle displacement field
// (output.fields) and the embedded-point displacements (output.contact_displacements).
struct ViewNeeds {
  bool fields = false, contact_displacements = false;
};
ViewNeeds view_needs(SnapshotView v, const draw::DrawParams& p);

// Everything a picture shows: the state and the run's history up to it.
struct ViewData {
  Snapshot snapshot;
  std::vector<SeriesSample> series;
  std::vector<CycleRecord> cycles;
  double period = 0.0;  // loading period T0 = t0 * t_s, s (0: unknown)
  std::string title;    // the scene's name
};

// The parameters a view starts from: disks coloured by radius; contacts:
// force chains over pale disks coloured by contact number; vortex: arrows over
// plain pale disks; dashboard: force chains beside the plots.
draw::DrawParams default_params(SnapshotView v);

struct RenderedImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // rows top-down
  // Where things were drawn, so that callers and tests can find them.
  bool has_scene = false;
  draw::ViewTransform scene_view;
  draw::DrawParams params;
  draw::DrawResult result;
  std::vector<std::pair<std::string, draw::plot::Frame>> plots;  // "loop", "gamma_p", "sliding", "m_r", "zeta", "energy"
  std::string gl_renderer;
  const draw::plot::Frame* plot(const std::string& name) const;
};

// An OSMesa context, the renderer's GL objects and an ImGui context, created
// once and reused for many pictures of one size (`ratchet run
// --snapshot-every`). Everything lives on the constructing thread: ImGui's
// context is global (docs/building.md §8), so one OffscreenRenderer at a time.
// Throws OsmesaUnavailable, std::invalid_argument (size) or std::runtime_error.
class OffscreenRenderer {
 public:
  OffscreenRenderer(int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int width() const;
  int height() const;
  // One picture; the same as render_offscreen() of the same data, every time.
  RenderedImage render(const ViewData& data, SnapshotView view, const draw::DrawParams& params);
  // A picture composed by the caller in one frame of the same renderer and
  // ImGui context (`ratchet report`'s figures): `compose` draws scene layers
  // with the renderer and plots on ImGui's background draw list.
  RenderedImage render_custom(const std::function<void(draw::Renderer&, RenderedImage&)>& compose);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Renders one picture (creates and destroys an OffscreenRenderer on this
// thread). Throws like OffscreenRenderer.
RenderedImage render_offscreen(const ViewData& data, SnapshotView view, int width, int height,
                               const draw::DrawParams& params);
inline RenderedImage render_offscreen(const ViewData& data, SnapshotView view, int width, int height) {
  return render_offscreen(data, view, width, height, default_params(view));
}

// Two runs' scene views side by side, A in the left half and B in the right,
// each as scene_panel draws a single view (caption, box, legends). `view`
// must be a scene view (disks, contacts, embedded, vortex, ratchet).
RenderedImage render_pair_offscreen(const ViewData& a, const ViewData& b, SnapshotView view, int width, int height,
                                    const draw::DrawParams& params);
bool is_scene_view(SnapshotView v);

// PNG output lives with the renderer (the viewer's screenshots use it too).
using draw::check_writable;
using draw::write_png;

}  // namespace ratchet

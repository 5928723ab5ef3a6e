// The CPU half of the renderer: a Snapshot turned into instance arrays (one
// entry per disk, one per line segment) that the GPU draws in one instanced
// call each. Kept free of GL so it can be tested and reused (e.g. to find
// where a contact was drawn).
#pragma once

#include <memory>
#include <vector>

#include "ratchet/draw/colormap.h"
#include "ratchet/draw/draw_params.h"
#include "ratchet/snapshot.h"
#include "ratchet/vortex.h"

namespace ratchet::draw {

// 20 bytes per disk: position and radius in metres, angle, colour.
struct DiskInstance {
  float x, y, r, phi;
  Rgba8 color;
};
// A segment in world coordinates with a width in pixels (lines keep their
// width when zooming), 24 bytes.
struct SegmentInstance {
  float x0, y0, x1, y1;
  float width_px;
  Rgba8 color;
};

// The q-quantile (0..1) of `v` (a copy is partially sorted); 0 for an empty vector.
double quantile(std::vector<double> v, double q);

// The vortex cells of the snapshot's displacement field: s.vortex when the
// producer attached them (tracked), else found here (untracked); null
// without a displacement field.
std::shared_ptr<const VortexCells> vortex_cells_of(const Snapshot& s);
// The coarse-grained vorticity at each disk centre (bilinear between grid
// nodes; 0 at invalid nodes), per cycle.
std::vector<double> disk_vorticity(const Snapshot& s, const VortexCells& cells);

// The scale the disks of `s` are coloured with under `p`. `cells`: the
// vortex cells if the caller has them (the vorticity field), else found.
ColorScale color_scale(const Snapshot& s, const DrawParams& p, const VortexCells* cells = nullptr);
std::vector<DiskInstance> disk_instances(const Snapshot& s, const DrawParams& p, const ColorScale& scale,
                                         const VortexCells* cells = nullptr);

// Force chains: disk-disk contacts as centre-to-centre segments, wall contacts
// from the disk centre to the contact point. Sliding contacts come last so
// that they are drawn on top.
std::vector<SegmentInstance> contact_segments(const Snapshot& s, const DrawParams& p);
// The normal force drawn at full width: p.force_ref, or the largest f_n.
double force_reference(const Snapshot& s, const DrawParams& p);
float contact_width_px(double fn, double fref, const DrawParams& p);

std::vector<SegmentInstance> wall_segments(const Snapshot& s, const DrawParams& p);

// The per-cycle displacement field minus its least-squares affine fit
// u ~ (a0 + a1 x + a2 y, a3 + a4 x + a5 y): the fit holds the uniform
// deformation of the box (x dL1/L1, y dL2/L2) and any rigid shift, so what is
// left is the non-affine part, the vortices.
struct VortexField {
  bool valid = false;               // false: the snapshot has no displacement field
  std::vector<double> ux, uy;       // non-affine displacement per disk, m
  double affine[6] = {0, 0, 0, 0, 0, 0};
  double clip_length = 0.0;         // m: longer arrows are clipped to this (p.vortex_clip quantile)
  double magnification = 1.0;       // drawn length / displacement
  int clipped = 0;                  // how many arrows were clipped
  int rattlers = 0;                 // disks left out (the cycle's rattlers: no arrow, a grey ring)
};
// Automatic magnification: an arrow of clip_length is drawn one mean disk diameter long.
VortexField vortex_field(const Snapshot& s, const DrawParams& p);
// Arrows (shaft + two head strokes) at the disk centres. `px_per_m` sizes the heads.
std::vector<SegmentInstance> vortex_arrows(const Snapshot& s, const VortexField& f, const DrawParams& p,
                                           double px_per_m);

// The vorticity shading: one filled rectangle per valid grid node (a segment
// as wide as the node is tall), coloured on a diverging map symmetric about 0
// up to `omega_max`, with p.shading_alpha.
std::vector<SegmentInstance> vorticity_shading(const VortexCells& c, const DrawParams& p, double px_per_m,
                                               double omega_max);
// The range of that map: the p.quantile quantile of |omega| over valid nodes.
double vorticity_range(const VortexCells& c, double q);
// Each cell as a circle of its equivalent radius at its centroid.
std::vector<SegmentInstance> cell_outlines(const VortexCells& c, const DrawParams& p);

// The contact view: two arrows from each contact point, s_i and s_j (see
// EmbeddedContactDisplacement), at a common magnification. A sticking contact
// shows two equal arrows; a sliding one two that part.
struct EmbeddedArrows {
  bool valid = false;          // false: the snapshot has no contact picture
  double magnification = 1.0;  // drawn length / displacement
  double clip_length = 0.0;    // m: longer arrows are clipped to this (p.vortex_clip quantile)
  int contacts = 0, clipped = 0;
  std::vector<SegmentInstance> segments;
};
EmbeddedArrows embedded_arrows(const Snapshot& s, const DrawParams& p, double px_per_m);

// An arrow from (x0, y0) to (x1, y1): the shaft and two head strokes, 30 % of
// the arrow, 2.5 to 8 px (none when the arrow is under 2 px: a dot).
void append_arrow(std::vector<SegmentInstance>& out, double x0, double y0, double x1, double y1, float width_px,
                  Rgba8 c, double px_per_m);

// The disk under world point (x, y), or -1 (the topmost, i.e. the last drawn, wins).
int pick_disk(const Snapshot& s, double x, double y);

}  // namespace ratchet::draw

// The CPU half of the renderer: a Snapshot turned into instance arrays (one
// entry per disk, one per line segment) that the GPU draws in one instanced
// call each. Kept free of GL so it can be tested and reused (e.g. to find
// where a contact was drawn).
#pragma once

#include <vector>

#include "ratchet/draw/colormap.h"
#include "ratchet/draw/draw_params.h"
#include "ratchet/snapshot.h"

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

// The scale the disks of `s` are coloured with under `p`.
ColorScale color_scale(const Snapshot& s, const DrawParams& p);
std::vector<DiskInstance> disk_instances(const Snapshot& s, const DrawParams& p, const ColorScale& scale);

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
};
// Automatic magnification: an arrow of clip_length is drawn one mean disk diameter long.
VortexField vortex_field(const Snapshot& s, const DrawParams& p);
// Arrows (shaft + two head strokes) at the disk centres. `px_per_m` sizes the heads.
std::vector<SegmentInstance> vortex_arrows(const Snapshot& s, const VortexField& f, const DrawParams& p,
                                           double px_per_m);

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

// The disk under world point (x, y), or -1 (the topmost, i.e. the last drawn, wins).
int pick_disk(const Snapshot& s, double x, double y);

}  // namespace ratchet::draw

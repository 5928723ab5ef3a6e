// What to draw and how: a plain struct with usable defaults. The renderer
// reads it per frame; the viewer's panels and `ratchet snapshot` fill it.
#pragma once

#include "ratchet/draw/colormap.h"

namespace ratchet::draw {

struct DrawParams {
  Rgba background{1.0f, 1.0f, 1.0f, 1.0f};
  bool clear = true;  // clear the viewport with `background` first

  // Disks.
  bool disks = true;
  ColorField color = ColorField::radius;
  Rgba uniform_color{0.72f, 0.76f, 0.84f, 1.0f};
  float outline_px = 1.0f;        // darker rim, so touching disks stay apart
  bool rotation_marker = true;    // a spoke at angle phi (starts off-centre: the centre keeps the fill colour)
  // Under the contact or vortex layers the disks are drawn pale, so that the
  // lines carry the picture.
  float pale_under_overlays = 0.65f;  // 0: unchanged, 1: white
  double quantile = 0.98;        // colour ranges of unbounded fields end at this quantile

  // Contacts (force chains): a segment between the centres of the two disks
  // (to the contact point for a wall), width growing with the normal force.
  bool contacts = false;
  bool wall_contacts = true;
  float force_width_min_px = 0.75f;
  float force_width_max_px = 7.0f;
  double force_ref = 0.0;         // N drawn at the maximum width; 0: the largest f_n of the snapshot
  Rgba contact_color{0.22f, 0.22f, 0.24f, 1.0f};
  Rgba sliding_color{0.90f, 0.08f, 0.06f, 1.0f};  // |f_t| = mu f_n: red, unmistakable against grey

  // Vortex view: per-cycle displacement arrows at disk centres after removing
  // the affine (uniform box deformation) part of the field.
  bool vortex = false;
  double vortex_magnification = 0.0;  // arrow length / displacement; 0: automatic (see geometry.h)
  double vortex_clip = 0.90;          // arrows longer than this quantile of lengths are clipped to it
  float arrow_width_px = 1.4f;
  Rgba arrow_color{0.05f, 0.15f, 0.55f, 1.0f};
  // Rattlers in the vortex view: a grey ring of this width (fraction of the radius).
  Rgba rattler_color{0.55f, 0.55f, 0.55f, 1.0f};
  float rattler_ring = 0.3f;
  // Under the arrows: the coarse-grained vorticity as shading (red turning
  // counter-clockwise, blue clockwise) and the detected vortex cells as
  // circles of their equivalent radius (ratchet/vortex.h).
  bool vorticity_shading = true;
  float shading_alpha = 0.45f;
  bool vortex_cells = true;
  float cell_width_px = 2.0f;
  Rgba cell_ccw_color{0.75f, 0.05f, 0.05f, 1.0f};
  Rgba cell_cw_color{0.05f, 0.20f, 0.75f, 1.0f};

  // Contact view (the paper's contact picture): at each contact, the
  // displacements over the last cycle of the two embedded material points,
  // relative to the contact point. Needs output.contact_displacements.
  bool embedded = false;
  double embedded_magnification = 0.0;  // arrow length / displacement; 0: automatic (as the vortex arrows)
  Rgba embedded_i_color{0.85f, 0.40f, 0.00f, 1.0f};  // the point on disk i
  Rgba embedded_j_color{0.00f, 0.50f, 0.55f, 1.0f};  // the point on disk j

  // Ratchet contacts (docs/model.md §8.10): at each whole-cycle contact that
  // slid over the last cycle, an arrow along its tangent the way disk i's
  // surface slid against disk j's, its length ~ the slip; the ratchet
  // contacts (age >= analysis.ratchet_cycles) coloured by their age, the
  // younger ones thin and grey.
  bool ratchet = false;
  double ratchet_magnification = 0.0;  // arrow length / slip; 0: automatic (the p.vortex_clip quantile one mean radius)
  float ratchet_width_px = 2.4f;
  Rgba ratchet_young_color{0.40f, 0.40f, 0.42f, 1.0f};

  // Walls: the four sides of the box, with the measured stress on the moving ones.
  bool walls = true;
  float wall_width_px = 3.0f;
  Rgba wall_color{0.10f, 0.10f, 0.10f, 1.0f};
  bool wall_labels = true;  // sigma_1 and sigma_2 as measured, in units of P0, beside the walls
};

}  // namespace ratchet::draw

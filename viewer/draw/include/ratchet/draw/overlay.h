// Text and legends over the scene, on an ImDrawList: a caption with the
// state, the colour bar of the disk field, the meaning of the line colours.
#pragma once

#include <imgui.h>

#include <string>

#include "ratchet/draw/colormap.h"
#include "ratchet/draw/draw_params.h"
#include "ratchet/draw/renderer.h"
#include "ratchet/draw/view.h"
#include "ratchet/snapshot.h"

namespace ratchet::draw {

// "cycle 2   t = 0.2327 s   150 disks   z = 3.71   sliding 4/265".
std::string snapshot_caption(const Snapshot& s);

// `text` with its "   " separators turned into line breaks where a line
// would be wider than `max_w` pixels (current font).
std::string wrap_fields(const std::string& text, float max_w);

// Text with a translucent backing box; returns the box's bottom-left corner.
ImVec2 draw_text_box(ImDrawList* dl, ImVec2 pos, const std::string& text, ImU32 fg = IM_COL32(20, 20, 20, 255),
                     ImU32 bg = IM_COL32(255, 255, 255, 215));

// A horizontal colour bar (or integer swatches) for `scale` of width `w`
// at `pos`; returns its height.
float draw_color_legend(ImDrawList* dl, ImVec2 pos, float w, const ColorScale& scale);

// The legend of the line layers that `p` enables (force chains, sliding,
// arrows and their magnification): its size, and drawing it.
ImVec2 line_legend_size(const DrawParams& p, const DrawResult& r);
ImVec2 draw_line_legend(ImDrawList* dl, ImVec2 pos, const DrawParams& p, const DrawResult& r);
// Width and height of the colour legend draw_color_legend draws.
float color_legend_height();

// The measured stresses of the two moving walls, in units of P0, outside the
// box: over the top wall (sigma_2) and under the bottom right corner (sigma_1).
// A caller leaves wall_label_height() free above and below the box.
void draw_wall_labels(ImDrawList* dl, const Snapshot& s, const ViewTransform& view);
std::string wall_label(const Snapshot& s, int axis);  // "right wall: sigma1 = 1.002 P0 (applied 1.000)"
float wall_label_height();

// What the viewer's tooltip says about disk k: id, radius, position,
// velocity, rotation, and each contact with its forces.
std::string disk_tooltip(const Snapshot& s, int k, int max_contacts = 12);

}  // namespace ratchet::draw

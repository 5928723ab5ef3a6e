// The view transform: world (metres, y up) <-> framebuffer pixels (origin at
// the top-left, y down, the ImGui convention), for a viewport rectangle of
// the framebuffer. Pan, zoom about a point, fit to the box.
#pragma once

namespace ratchet::draw {

struct Vec2d {
  double x = 0.0, y = 0.0;
};

struct ViewTransform {
  double cx = 0.0, cy = 0.0;  // world point shown at the viewport centre
  double scale = 1.0;         // pixels per metre
  double vx = 0.0, vy = 0.0;  // viewport origin in framebuffer pixels (top-left)
  double vw = 1.0, vh = 1.0;  // viewport size in pixels

  // The whole box [0,w]x[0,h] centred in the viewport (rounded to whole
  // pixels) with `margin_px` free on the tighter side.
  static ViewTransform fit(double box_w, double box_h, double vx, double vy, double vw, double vh,
                           double margin_px = 12.0);

  Vec2d to_pixel(double x, double y) const { return {vx + vw * 0.5 + (x - cx) * scale, vy + vh * 0.5 - (y - cy) * scale}; }
  Vec2d to_world(double px, double py) const {
    return {cx + (px - vx - vw * 0.5) / scale, cy - (py - vy - vh * 0.5) / scale};
  }
  // Moves the picture by (dx, dy) pixels (a mouse drag).
  void pan_pixels(double dx, double dy) {
    cx -= dx / scale;
    cy += dy / scale;
  }
  // Zooms by `factor` keeping the world point under pixel (px, py) in place.
  void zoom_at(double px, double py, double factor);
  bool contains_pixel(double px, double py) const { return px >= vx && py >= vy && px < vx + vw && py < vy + vh; }
};

}  // namespace ratchet::draw

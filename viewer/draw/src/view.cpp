#include <algorithm>
#include <cmath>

#include "ratchet/draw/view.h"

namespace ratchet::draw {

ViewTransform ViewTransform::fit(double box_w, double box_h, double vx, double vy, double vw, double vh,
                                 double margin_px) {
  ViewTransform t;
  // Whole pixels: GL's viewport is integral, and the transform must be the
  // one GL applies for pixels to land where to_pixel() says.
  t.vx = std::floor(vx);
  t.vy = std::floor(vy);
  t.vw = std::max(std::floor(vx + vw) - t.vx, 1.0);
  t.vh = std::max(std::floor(vy + vh) - t.vy, 1.0);
  t.cx = 0.5 * box_w;
  t.cy = 0.5 * box_h;
  const double aw = std::max(t.vw - 2 * margin_px, 1.0), ah = std::max(t.vh - 2 * margin_px, 1.0);
  t.scale = (box_w > 0 && box_h > 0) ? std::min(aw / box_w, ah / box_h) : 1.0;
  return t;
}

void ViewTransform::zoom_at(double px, double py, double factor) {
  const Vec2d w = to_world(px, py);
  scale *= factor;
  const Vec2d w2 = to_world(px, py);
  cx += w.x - w2.x;
  cy += w.y - w2.y;
}

}  // namespace ratchet::draw

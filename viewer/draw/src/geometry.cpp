#include "ratchet/draw/geometry.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ratchet::draw {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

namespace {

double mean_radius(const Snapshot& s) {
  if (s.r.empty()) return 0.0;
  return std::accumulate(s.r.begin(), s.r.end(), 0.0) / static_cast<double>(s.r.size());
}

bool rattlers_known(const Snapshot& s) { return !s.rattler.empty() && s.rattler.size() == s.x.size(); }

bool has_displacement(const Snapshot& s) { return !s.dx.empty() && s.dx.size() == s.x.size() && s.dy.size() == s.x.size(); }

Rgba pale(Rgba c, float amount) {
  c.r += (1.0f - c.r) * amount;
  c.g += (1.0f - c.g) * amount;
  c.b += (1.0f - c.b) * amount;
  return c;
}

}  // namespace

std::shared_ptr<const VortexCells> vortex_cells_of(const Snapshot& s) {
  if (s.vortex) return s.vortex;
  if (!has_displacement(s) || !(s.box_w > 0) || !(s.box_h > 0)) return nullptr;
  return std::make_shared<const VortexCells>(find_vortex_cells(s.x, s.y, s.dx, s.dy, s.box_w, s.box_h, {}, s.rattler));
}

std::vector<double> disk_vorticity(const Snapshot& s, const VortexCells& c) {
  std::vector<double> out(s.x.size(), 0.0);
  if (c.nx < 1 || c.ny < 1 || c.omega.size() != static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny))
    return out;
  auto node = [&](int i, int j, double& w) {
    i = std::clamp(i, 0, c.nx - 1);
    j = std::clamp(j, 0, c.ny - 1);
    const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(c.nx) + static_cast<std::size_t>(i);
    if (!c.valid[k]) {
      w = 0.0;
      return 0.0;
    }
    return c.omega[k];
  };
  for (std::size_t d = 0; d < s.x.size(); ++d) {
    // Node (i, j) sits at ((i + 0.5) hx, (j + 0.5) hy).
    const double gx = s.x[d] / c.hx - 0.5, gy = s.y[d] / c.hy - 0.5;
    const int i0 = static_cast<int>(std::floor(gx)), j0 = static_cast<int>(std::floor(gy));
    const double fx = std::clamp(gx - i0, 0.0, 1.0), fy = std::clamp(gy - j0, 0.0, 1.0);
    double sum = 0, wsum = 0;
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        double w = (di ? fx : 1 - fx) * (dj ? fy : 1 - fy);
        const double v = node(i0 + di, j0 + dj, w);
        sum += w * v;
        wsum += w;
      }
    out[d] = wsum > 0 ? sum / wsum : 0.0;  // invalid nodes drop out of the weights
  }
  return out;
}

double vorticity_range(const VortexCells& c, double q) {
  std::vector<double> a;
  a.reserve(c.omega.size());
  for (std::size_t k = 0; k < c.omega.size(); ++k)
    if (c.valid[k]) a.push_back(std::abs(c.omega[k]));
  return std::max(quantile(a, q), 1e-300);
}

std::vector<SegmentInstance> vorticity_shading(const VortexCells& c, const DrawParams& p, double px_per_m,
                                               double omega_max) {
  std::vector<SegmentInstance> out;
  out.reserve(c.omega.size());
  ColorScale sc;
  sc.map = ColorMap::diverging;
  sc.lo = -omega_max;
  sc.hi = omega_max;
  // A node's rectangle: a horizontal segment as thick as the node is tall
  // (its antialiased edges, half covered, meet the next row's), shortened by the square
  // caps the segment shader adds (half a width past each end). Nodes are
  // nearly square (the box divided evenly at the mean disk spacing); a node
  // narrower than tall overlaps its neighbours by the difference.
  const float thick = static_cast<float>(c.hy * px_per_m);
  const double half = std::max(0.5 * c.hx - 0.5 * thick / px_per_m, 1e-3 * c.hx);
  for (int j = 0; j < c.ny; ++j)
    for (int i = 0; i < c.nx; ++i) {
      const std::size_t k = static_cast<std::size_t>(j) * static_cast<std::size_t>(c.nx) + static_cast<std::size_t>(i);
      if (!c.valid[k]) continue;
      Rgba col = sc.color_of(c.omega[k]);
      col.a = p.shading_alpha;
      const double x = (i + 0.5) * c.hx, y = (j + 0.5) * c.hy;
      out.push_back({static_cast<float>(x - half), static_cast<float>(y), static_cast<float>(x + half),
                     static_cast<float>(y), thick, to_rgba8(col)});
    }
  return out;
}

std::vector<SegmentInstance> cell_outlines(const VortexCells& c, const DrawParams& p) {
  std::vector<SegmentInstance> out;
  constexpr int kSides = 40;
  const Rgba8 ccw = to_rgba8(p.cell_ccw_color), cw = to_rgba8(p.cell_cw_color);
  for (const VortexCell& cell : c.cells) {
    for (int k = 0; k < kSides; ++k) {
      const double a0 = 2 * M_PI * k / kSides, a1 = 2 * M_PI * (k + 1) / kSides;
      out.push_back({static_cast<float>(cell.cx + cell.radius * std::cos(a0)),
                     static_cast<float>(cell.cy + cell.radius * std::sin(a0)),
                     static_cast<float>(cell.cx + cell.radius * std::cos(a1)),
                     static_cast<float>(cell.cy + cell.radius * std::sin(a1)), p.cell_width_px,
                     cell.sense > 0 ? ccw : cw});
    }
  }
  return out;
}

ColorScale color_scale(const Snapshot& s, const DrawParams& p, const VortexCells* cells) {
  ColorScale c;
  c.field = p.color;
  c.valid = true;
  switch (p.color) {
    case ColorField::uniform:
      c.label = "";
      break;
    case ColorField::radius: {
      c.map = ColorMap::viridis;
      if (!s.r.empty()) {
        const auto [lo, hi] = std::minmax_element(s.r.begin(), s.r.end());
        c.lo = *lo * 1e3;
        c.hi = *hi * 1e3;
      }
      c.label = "radius / mm";
      break;
    }
    case ColorField::rotation: {
      // Signed, symmetric about no rotation; the range ends at a quantile so
      // that one spinning rattler does not wash out the rest.
      c.map = ColorMap::diverging;
      std::vector<double> a(s.phi.size());
      std::transform(s.phi.begin(), s.phi.end(), a.begin(), [](double v) { return std::abs(v); });
      const double m = std::max(quantile(a, p.quantile), 1e-12);
      c.lo = -m;
      c.hi = m;
      c.label = "rotation phi / rad";
      break;
    }
    case ColorField::coordination: {
      c.map = ColorMap::discrete;
      c.lo = 0;
      c.hi = s.z.empty() ? 6 : std::max(6, *std::max_element(s.z.begin(), s.z.end()));
      c.label = "contacts per disk";
      break;
    }
    case ColorField::displacement: {
      c.map = ColorMap::viridis;
      if (!has_displacement(s)) {
        c.valid = false;
        c.label = "no displacement field (output.fields = false)";
        break;
      }
      const double rm = std::max(mean_radius(s), 1e-300);
      std::vector<double> m(s.dx.size());
      for (std::size_t i = 0; i < m.size(); ++i) m[i] = std::hypot(s.dx[i], s.dy[i]) / rm;
      c.lo = 0.0;
      c.hi = std::max(quantile(m, p.quantile), 1e-12);
      c.label = "|d| per cycle / mean radius";
      break;
    }
    case ColorField::vorticity: {
      c.map = ColorMap::diverging;
      std::shared_ptr<const VortexCells> found;
      if (!cells) cells = (found = vortex_cells_of(s)).get();
      if (!cells) {
        c.valid = false;
        c.label = "no displacement field (output.fields = false)";
        break;
      }
      const double m = vorticity_range(*cells, p.quantile);
      c.lo = -m;
      c.hi = m;
      c.label = "vorticity per cycle (coarse-grained)";
      break;
    }
  }
  return c;
}

std::vector<DiskInstance> disk_instances(const Snapshot& s, const DrawParams& p, const ColorScale& scale,
                                         const VortexCells* cells) {
  const std::size_t n = std::min({s.x.size(), s.y.size(), s.r.size()});
  std::vector<DiskInstance> out(n);
  std::vector<double> omega;
  if (scale.valid && scale.field == ColorField::vorticity) {
    std::shared_ptr<const VortexCells> found;
    if (!cells) cells = (found = vortex_cells_of(s)).get();
    if (cells) omega = disk_vorticity(s, *cells);
  }
  const float paleness = (p.contacts || p.vortex || p.ratchet) ? p.pale_under_overlays : 0.0f;
  const double rm = std::max(mean_radius(s), 1e-300);
  for (std::size_t i = 0; i < n; ++i) {
    Rgba c = p.uniform_color;
    if (scale.valid) {
      switch (scale.field) {
        case ColorField::uniform: break;
        case ColorField::radius: c = scale.color_of(s.r[i] * 1e3); break;
        case ColorField::rotation: c = scale.color_of(i < s.phi.size() ? s.phi[i] : 0.0); break;
        case ColorField::coordination: c = scale.color_of(i < s.z.size() ? s.z[i] : 0); break;
        case ColorField::displacement: c = scale.color_of(std::hypot(s.dx[i], s.dy[i]) / rm); break;
        case ColorField::vorticity: c = scale.color_of(i < omega.size() ? omega[i] : 0.0); break;
      }
    }
    out[i] = {static_cast<float>(s.x[i]), static_cast<float>(s.y[i]), static_cast<float>(s.r[i]),
              static_cast<float>(i < s.phi.size() ? s.phi[i] : 0.0), to_rgba8(pale(c, paleness))};
  }
  // The vortex view leaves the rattlers out of its field: they are drawn as
  // hollow grey rings (a grey disk under a smaller one of the background).
  if (p.vortex && rattlers_known(s)) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!s.rattler[i]) continue;
      out[i].color = to_rgba8(p.rattler_color);
      out.push_back({out[i].x, out[i].y, out[i].r * (1.0f - p.rattler_ring), out[i].phi, to_rgba8(p.background)});
    }
  }
  return out;
}

double force_reference(const Snapshot& s, const DrawParams& p) {
  if (p.force_ref > 0) return p.force_ref;
  double m = 0.0;
  for (const auto& c : s.contacts) m = std::max(m, c.fn);
  return m > 0 ? m : 1.0;
}

float contact_width_px(double fn, double fref, const DrawParams& p) {
  const double t = std::clamp(fn / fref, 0.0, 1.0);
  return p.force_width_min_px + static_cast<float>(t) * (p.force_width_max_px - p.force_width_min_px);
}

std::vector<SegmentInstance> contact_segments(const Snapshot& s, const DrawParams& p) {
  std::vector<SegmentInstance> normal, sliding;
  normal.reserve(s.contacts.size());
  const double fref = force_reference(s, p);
  const Rgba8 grey = to_rgba8(p.contact_color), red = to_rgba8(p.sliding_color);
  const int n = static_cast<int>(s.x.size());
  for (const auto& c : s.contacts) {
    if (c.i < 0 || c.i >= n || c.j >= n) continue;
    SegmentInstance g{};
    g.x0 = static_cast<float>(s.x[c.i]);
    g.y0 = static_cast<float>(s.y[c.i]);
    if (c.j >= 0) {
      g.x1 = static_cast<float>(s.x[c.j]);
      g.y1 = static_cast<float>(s.y[c.j]);
    } else {
      if (!p.wall_contacts) continue;
      g.x1 = static_cast<float>(c.cx);
      g.y1 = static_cast<float>(c.cy);
    }
    g.width_px = contact_width_px(c.fn, fref, p);
    g.color = c.sliding ? red : grey;
    (c.sliding ? sliding : normal).push_back(g);
  }
  normal.insert(normal.end(), sliding.begin(), sliding.end());
  return normal;
}

std::vector<SegmentInstance> wall_segments(const Snapshot& s, const DrawParams& p) {
  const auto w = static_cast<float>(s.box_w), h = static_cast<float>(s.box_h);
  const Rgba8 c = to_rgba8(p.wall_color);
  const float lw = p.wall_width_px;
  return {{0, 0, w, 0, lw, c}, {w, 0, w, h, lw, c}, {w, h, 0, h, lw, c}, {0, h, 0, 0, lw, c}};
}

VortexField vortex_field(const Snapshot& s, const DrawParams& p) {
  VortexField f;
  if (!has_displacement(s) || s.x.size() < 3) return f;
  const std::size_t n = s.x.size();
  // The same fit the vortex cells remove, without the rattlers; they get no
  // arrow (their motion is the rattling, not the field).
  const bool skip = rattlers_known(s);
  affine_fit(s.x, s.y, s.dx, s.dy, f.affine, skip ? s.rattler : std::vector<std::uint8_t>{});
  f.ux.resize(n);
  f.uy.resize(n);
  std::vector<double> len;
  len.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (skip && s.rattler[i]) {
      f.ux[i] = f.uy[i] = 0.0;
      ++f.rattlers;
      continue;
    }
    f.ux[i] = s.dx[i] - (f.affine[0] + f.affine[1] * s.x[i] + f.affine[2] * s.y[i]);
    f.uy[i] = s.dy[i] - (f.affine[3] + f.affine[4] * s.x[i] + f.affine[5] * s.y[i]);
    len.push_back(std::hypot(f.ux[i], f.uy[i]));
  }
  f.clip_length = quantile(len, p.vortex_clip);
  for (double l : len) f.clipped += l > f.clip_length;
  const double rm = mean_radius(s);
  f.magnification = p.vortex_magnification > 0 ? p.vortex_magnification
                    : f.clip_length > 0       ? 2.0 * rm / f.clip_length
                                              : 1.0;
  f.valid = true;
  return f;
}

namespace {

}  // namespace

void append_arrow(std::vector<SegmentInstance>& out, double x0, double y0, double x1, double y1, float width_px,
                  Rgba8 c, double px_per_m) {
  const double ax = x1 - x0, ay = y1 - y0, lw = std::hypot(ax, ay);
  out.push_back({static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1), static_cast<float>(y1),
                 width_px, c});
  if (lw * px_per_m < 2.0) return;
  const double cosh = std::cos(0.45), sinh = std::sin(0.45);  // heads open at about 26 degrees
  const double hl = std::clamp(0.3 * lw * px_per_m, 2.5, 8.0) / px_per_m;
  const double bx = -ax / lw * hl, by = -ay / lw * hl;
  for (double sgn : {1.0, -1.0}) {
    const double hx = bx * cosh - sgn * by * sinh, hy = sgn * bx * sinh + by * cosh;
    out.push_back({static_cast<float>(x1), static_cast<float>(y1), static_cast<float>(x1 + hx),
                   static_cast<float>(y1 + hy), width_px, c});
  }
}

std::vector<SegmentInstance> vortex_arrows(const Snapshot& s, const VortexField& f, const DrawParams& p,
                                           double px_per_m) {
  std::vector<SegmentInstance> out;
  if (!f.valid) return out;
  out.reserve(3 * f.ux.size());
  const Rgba8 c = to_rgba8(p.arrow_color);
  for (std::size_t i = 0; i < f.ux.size(); ++i) {
    double ux = f.ux[i], uy = f.uy[i];
    const double l = std::hypot(ux, uy);
    if (l <= 0) continue;
    if (f.clip_length > 0 && l > f.clip_length) {  // clipped outliers keep their direction
      ux *= f.clip_length / l;
      uy *= f.clip_length / l;
    }
    // The arrow is centred on the disk so that the field lines read continuously.
    const double ax = ux * f.magnification, ay = uy * f.magnification;
    append_arrow(out, s.x[i] - 0.5 * ax, s.y[i] - 0.5 * ay, s.x[i] + 0.5 * ax, s.y[i] + 0.5 * ay, p.arrow_width_px, c,
                 px_per_m);
  }
  return out;
}

EmbeddedArrows embedded_arrows(const Snapshot& s, const DrawParams& p, double px_per_m) {
  EmbeddedArrows a;
  if (s.embedded.empty()) return a;
  std::vector<double> len;
  len.reserve(2 * s.embedded.size());
  for (const auto& e : s.embedded) {
    len.push_back(std::hypot(e.six, e.siy));
    len.push_back(std::hypot(e.sjx, e.sjy));
  }
  a.clip_length = quantile(len, p.vortex_clip);
  // Automatic: an arrow of clip_length is drawn one mean radius long, so that
  // the two arrows of a contact stay within its two disks.
  a.magnification = p.embedded_magnification > 0 ? p.embedded_magnification
                    : a.clip_length > 0           ? mean_radius(s) / a.clip_length
                                                  : 1.0;
  a.contacts = static_cast<int>(s.embedded.size());
  a.segments.reserve(6 * s.embedded.size());
  const Rgba8 ci = to_rgba8(p.embedded_i_color), cj = to_rgba8(p.embedded_j_color);
  auto arrow = [&](double cx, double cy, double ux, double uy, Rgba8 c) {
    const double l = std::hypot(ux, uy);
    if (l <= 0) return;
    if (a.clip_length > 0 && l > a.clip_length) {
      ux *= a.clip_length / l;
      uy *= a.clip_length / l;
      ++a.clipped;
    }
    append_arrow(a.segments, cx, cy, cx + ux * a.magnification, cy + uy * a.magnification, p.arrow_width_px, c,
                 px_per_m);
  };
  for (const auto& e : s.embedded) {
    arrow(e.cx, e.cy, e.six, e.siy, ci);
    arrow(e.cx, e.cy, e.sjx, e.sjy, cj);
  }
  a.valid = true;
  return a;
}

int pick_disk(const Snapshot& s, double x, double y) {
  int hit = -1;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const double dx = x - s.x[i], dy = y - s.y[i];
    if (dx * dx + dy * dy <= s.r[i] * s.r[i]) hit = static_cast<int>(i);
  }
  return hit;
}

}  // namespace ratchet::draw

#include "ratchet/draw/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace ratchet::draw {

std::string snapshot_caption(const Snapshot& s) {
  const std::size_t n = s.x.size();
  const double z = s.z.empty() ? 0.0 : std::accumulate(s.z.begin(), s.z.end(), 0.0) / static_cast<double>(s.z.size());
  int dd = 0, sl = 0;
  for (const auto& c : s.contacts)
    if (c.j >= 0) {
      ++dd;
      sl += c.sliding;
    }
  char b[256];
  if (s.phase == 0)
    std::snprintf(b, sizeof b, "preparation   %zu disks   z = %.2f   sliding %d/%d", n, z, sl, dd);
  else
    std::snprintf(b, sizeof b, "cycle %d   t = %.4g s   %zu disks   z = %.2f   sliding %d/%d", s.cycle, s.time, n, z,
                  sl, dd);
  return b;
}

std::string wrap_fields(const std::string& text, float max_w) {
  std::string out, line;
  std::size_t a = 0;
  while (a <= text.size()) {
    std::size_t e = text.find("   ", a);
    if (e == std::string::npos) e = text.size();
    const std::string field = text.substr(a, e - a);
    const std::string trial = line.empty() ? field : line + "   " + field;
    if (!line.empty() && ImGui::CalcTextSize(trial.c_str()).x > max_w) {
      out += line + "\n";
      line = field;
    } else {
      line = trial;
    }
    a = e + 3;
  }
  return out + line;
}

ImVec2 draw_text_box(ImDrawList* dl, ImVec2 pos, const std::string& text, ImU32 fg, ImU32 bg) {
  const ImVec2 ts = ImGui::CalcTextSize(text.c_str());
  const ImVec2 p1(pos.x + ts.x + 8, pos.y + ts.y + 6);
  dl->AddRectFilled(pos, p1, bg, 3.0f);
  dl->AddText(ImVec2(pos.x + 4, pos.y + 3), fg, text.c_str());
  return ImVec2(pos.x, p1.y);
}

float draw_color_legend(ImDrawList* dl, ImVec2 pos, float w, const ColorScale& s) {
  if (s.field == ColorField::uniform) return 0.0f;
  const float fs = ImGui::GetFontSize();
  const ImU32 text = IM_COL32(20, 20, 20, 255);
  const float h = color_legend_height();
  dl->AddRectFilled(pos, ImVec2(pos.x + w, pos.y + h), IM_COL32(255, 255, 255, 215), 3.0f);
  dl->AddText(ImVec2(pos.x + 6, pos.y + 3), text, s.label.c_str());
  if (!s.valid) return fs + 8;
  const float x0 = pos.x + 6, x1 = pos.x + w - 6, y0 = pos.y + fs + 7, y1 = y0 + fs;
  char b[32];
  if (s.map == ColorMap::discrete) {
    const int lo = static_cast<int>(s.lo), hi = static_cast<int>(s.hi);
    const float cw = (x1 - x0) / static_cast<float>(hi - lo + 1);
    for (int k = lo; k <= hi; ++k) {
      const float a = x0 + cw * static_cast<float>(k - lo);
      dl->AddRectFilled(ImVec2(a + 1, y0), ImVec2(a + cw - 1, y1), to_imgui(s.color_of(k)));
      std::snprintf(b, sizeof b, "%d", k);
      dl->AddText(ImVec2(std::floor(a + 0.5f * cw - 0.5f * ImGui::CalcTextSize(b).x), y1 + 3), text, b);
    }
    return h;
  }
  constexpr int kSteps = 48;
  for (int k = 0; k < kSteps; ++k) {
    const float a = x0 + (x1 - x0) * static_cast<float>(k) / kSteps, e = x0 + (x1 - x0) * static_cast<float>(k + 1) / kSteps;
    const double v = s.lo + (s.hi - s.lo) * (k + 0.5) / kSteps;
    dl->AddRectFilled(ImVec2(a, y0), ImVec2(e + 0.5f, y1), to_imgui(s.color_of(v)));
  }
  dl->AddRect(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(90, 90, 90, 255));
  std::snprintf(b, sizeof b, "%.3g", s.lo);
  dl->AddText(ImVec2(x0, y1 + 3), text, b);
  std::snprintf(b, sizeof b, "%.3g", s.hi);
  dl->AddText(ImVec2(x1 - ImGui::CalcTextSize(b).x, y1 + 3), text, b);
  return h;
}

namespace {

std::vector<std::pair<ImU32, std::string>> line_legend_rows(const DrawParams& p, const DrawResult& r) {
  std::vector<std::pair<ImU32, std::string>> rows;
  char b[160];
  if (p.contacts) {
    std::snprintf(b, sizeof b, "contact, width ~ f_n <= %.3g N", r.force_ref);
    rows.emplace_back(to_imgui(p.contact_color), b);
    rows.emplace_back(to_imgui(p.sliding_color), "sliding: |f_t| = mu f_n");
  }
  if (p.vortex) {
    if (r.vortex.valid) {
      rows.emplace_back(to_imgui(p.arrow_color), "non-affine displacement");
      std::snprintf(b, sizeof b, "per cycle x%.3g, %d clipped", r.vortex.magnification, r.vortex.clipped);
      rows.emplace_back(0, b);
      if (r.vortex.rattlers > 0) {
        std::snprintf(b, sizeof b, "%d rattlers (rings) left out", r.vortex.rattlers);
        rows.emplace_back(to_imgui(p.rattler_color), b);
      }
      if (r.cells && p.vortex_cells) {
        int ccw = 0;
        for (const auto& c : r.cells->cells) ccw += c.sense > 0;
        const int cw = static_cast<int>(r.cells->cells.size()) - ccw;
        std::snprintf(b, sizeof b, "%d vortex cells counter-clockwise", ccw);
        rows.emplace_back(to_imgui(p.cell_ccw_color), b);
        std::snprintf(b, sizeof b, "%d clockwise (shading: vorticity)", cw);
        rows.emplace_back(to_imgui(p.cell_cw_color), b);
      }
    } else {
      rows.emplace_back(to_imgui(p.arrow_color), "no displacement field:");
      rows.emplace_back(0, "run with output.fields = true");
    }
  }
  if (p.embedded) {
    if (r.embedded.valid) {
      rows.emplace_back(to_imgui(p.embedded_i_color), "embedded point on disk i");
      rows.emplace_back(to_imgui(p.embedded_j_color), "embedded point on disk j");
      std::snprintf(b, sizeof b, "per cycle, rel. to the contact, x%.3g, %d clipped", r.embedded.magnification,
                    r.embedded.clipped);
      rows.emplace_back(0, b);
    } else {
      rows.emplace_back(to_imgui(p.embedded_i_color), "no contact picture:");
      rows.emplace_back(0, "run with output.contact_displacements = true");
    }
  }
  if (p.ratchet) {
    const RatchetArrows& a = r.ratchet;
    if (a.valid) {
      std::snprintf(b, sizeof b, "%d ratchet contacts: same way >= %d cycles", a.ratchet, a.K);
      rows.emplace_back(to_imgui(ratchet_age_color(a.K, a.K, a.max_age)), b);
      if (a.max_age > a.K) {
        std::snprintf(b, sizeof b, "... colour: age, up to %d cycles", a.max_age);
        rows.emplace_back(to_imgui(ratchet_age_color(a.max_age, a.K, a.max_age)), b);
      }
      std::snprintf(b, sizeof b, "%d younger sliders", a.sliding - a.ratchet);
      rows.emplace_back(to_imgui(p.ratchet_young_color), b);
      std::snprintf(b, sizeof b, "slip per cycle along t x%.3g, %d clipped", a.magnification, a.clipped);
      rows.emplace_back(0, b);
    } else {
      rows.emplace_back(to_imgui(p.ratchet_young_color), "no completed cycle yet");
    }
  }
  return rows;
}

}  // namespace

float color_legend_height() { return 3 * ImGui::GetFontSize() + 20; }

ImVec2 line_legend_size(const DrawParams& p, const DrawResult& r) {
  const auto rows = line_legend_rows(p, r);
  if (rows.empty()) return ImVec2(0, 0);
  float w = 0;
  for (const auto& row : rows) w = std::max(w, ImGui::CalcTextSize(row.second.c_str()).x);
  return ImVec2(w + 44, static_cast<float>(rows.size()) * (ImGui::GetFontSize() + 4) + 6);
}

ImVec2 draw_line_legend(ImDrawList* dl, ImVec2 pos, const DrawParams& p, const DrawResult& r) {
  const auto rows = line_legend_rows(p, r);
  const ImVec2 size = line_legend_size(p, r);
  if (rows.empty()) return size;
  const float fs = ImGui::GetFontSize();
  dl->AddRectFilled(pos, ImVec2(pos.x + size.x, pos.y + size.y), IM_COL32(255, 255, 255, 215), 3.0f);
  float y = pos.y + 3;
  for (const auto& [col, text] : rows) {
    if (col != 0) dl->AddLine(ImVec2(pos.x + 6, y + 0.5f * fs), ImVec2(pos.x + 32, y + 0.5f * fs), col, 3.0f);
    dl->AddText(ImVec2(pos.x + 38, y), IM_COL32(20, 20, 20, 255), text.c_str());
    y += fs + 4;
  }
  return size;
}

std::string wall_label(const Snapshot& s, int axis) {
  const double p0 = s.p0 > 0 ? s.p0 : 1.0;
  const double measured = axis == 0 ? s.sigma1_wall : s.sigma2_wall, applied = axis == 0 ? s.sigma1 : s.sigma2;
  char b[96];
  std::snprintf(b, sizeof b, "%s wall: sigma%d = %.3f P0 (applied %.3f)", axis == 0 ? "right" : "top", axis + 1,
                measured / p0, applied / p0);
  return b;
}

float wall_label_height() { return ImGui::GetFontSize() + 6; }

void draw_wall_labels(ImDrawList* dl, const Snapshot& s, const ViewTransform& v) {
  if (s.p0 <= 0 || s.x.empty()) return;
  const std::string l1 = wall_label(s, 0), l2 = wall_label(s, 1);
  const ImVec2 t1 = ImGui::CalcTextSize(l1.c_str()), t2 = ImGui::CalcTextSize(l2.c_str());
  const Vec2d top = v.to_pixel(0.5 * s.box_w, s.box_h), bottom_right = v.to_pixel(s.box_w, 0.0);
  const ImU32 fg = IM_COL32(20, 20, 20, 255);
  // Outside the box, so that no disk is hidden: sigma_2 centred over the top
  // wall, sigma_1 under the bottom right corner, ending at the right wall.
  dl->AddText(ImVec2(std::floor(static_cast<float>(top.x) - 0.5f * t2.x), std::floor(static_cast<float>(top.y) - t2.y - 4)),
              fg, l2.c_str());
  dl->AddText(ImVec2(std::floor(static_cast<float>(bottom_right.x) - t1.x), std::floor(static_cast<float>(bottom_right.y) + 4)),
              fg, l1.c_str());
}

std::string disk_tooltip(const Snapshot& s, int k, int max_contacts) {
  if (k < 0 || k >= static_cast<int>(s.x.size())) return {};
  char b[200];
  std::string out;
  const int z = k < static_cast<int>(s.z.size()) ? s.z[k] : 0;
  std::snprintf(b, sizeof b, "disk %d   r = %.4g mm   z = %d\n", k, 1e3 * s.r[k], z);
  out += b;
  std::snprintf(b, sizeof b, "x, y = %.5g, %.5g mm   v = %.3g, %.3g mm/s\n", 1e3 * s.x[k], 1e3 * s.y[k],
                k < static_cast<int>(s.vx.size()) ? 1e3 * s.vx[k] : 0.0,
                k < static_cast<int>(s.vy.size()) ? 1e3 * s.vy[k] : 0.0);
  out += b;
  std::snprintf(b, sizeof b, "phi = %.4g rad   omega = %.3g rad/s", k < static_cast<int>(s.phi.size()) ? s.phi[k] : 0.0,
                k < static_cast<int>(s.omega.size()) ? s.omega[k] : 0.0);
  out += b;
  int shown = 0, total = 0;
  for (const auto& c : s.contacts) {
    if (c.i != k && c.j != k) continue;
    ++total;
    if (shown >= max_contacts) continue;
    ++shown;
    static const char* walls[] = {"left wall", "bottom wall", "right wall", "top wall"};
    const int other = c.i == k ? c.j : c.i;
    std::string with = other >= 0 ? "disk " + std::to_string(other) : walls[std::clamp(-1 - other, 0, 3)];
    std::snprintf(b, sizeof b, "\n  %-12s f_n = %.3g N   f_t = %+.3g N%s", with.c_str(), c.fn, c.ft,
                  c.sliding ? "   sliding" : "");
    out += b;
  }
  if (total > shown) out += "\n  ... " + std::to_string(total - shown) + " more";
  if (total == 0) out += "\n  no contacts";
  return out;
}

}  // namespace ratchet::draw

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
    } else {
      rows.emplace_back(to_imgui(p.arrow_color), "no displacement field:");
      rows.emplace_back(0, "run with output.fields = true");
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

}  // namespace ratchet::draw

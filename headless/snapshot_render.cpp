#include "snapshot_render.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "osmesa_context.h"
#include "ratchet/draw/overlay.h"

namespace ratchet {

namespace fs = std::filesystem;

const std::vector<SnapshotView>& all_views() {
  static const std::vector<SnapshotView> v = {
      SnapshotView::disks,   SnapshotView::contacts, SnapshotView::embedded, SnapshotView::vortex,
      SnapshotView::ratchet, SnapshotView::loop,    SnapshotView::gamma_p,  SnapshotView::sliding,  SnapshotView::mr_zeta,
      SnapshotView::energy,  SnapshotView::dashboard};
  return v;
}

const char* to_string(SnapshotView v) {
  switch (v) {
    case SnapshotView::disks: return "disks";
    case SnapshotView::contacts: return "contacts";
    case SnapshotView::embedded: return "embedded";
    case SnapshotView::vortex: return "vortex";
    case SnapshotView::ratchet: return "ratchet";
    case SnapshotView::loop: return "loop";
    case SnapshotView::gamma_p: return "gamma_p";
    case SnapshotView::sliding: return "sliding";
    case SnapshotView::mr_zeta: return "mr_zeta";
    case SnapshotView::energy: return "energy";
    case SnapshotView::dashboard: return "dashboard";
  }
  return "?";
}

bool parse_view(const std::string& s, SnapshotView& out) {
  for (SnapshotView v : all_views())
    if (s == to_string(v)) {
      out = v;
      return true;
    }
  return false;
}

std::string view_names(const char* sep) {
  std::string out;
  for (SnapshotView v : all_views()) out += (out.empty() ? "" : sep) + std::string(to_string(v));
  return out;
}

ViewNeeds view_needs(SnapshotView v, const draw::DrawParams& p) {
  ViewNeeds n;
  n.fields = v == SnapshotView::vortex || p.vortex ||
             (p.disks && (p.color == draw::ColorField::displacement || p.color == draw::ColorField::vorticity));
  n.contact_displacements = v == SnapshotView::embedded || p.embedded;
  return n;
}

draw::DrawParams default_params(SnapshotView v) {
  draw::DrawParams p;
  switch (v) {
    case SnapshotView::disks: break;
    case SnapshotView::contacts:
    case SnapshotView::dashboard:
      p.contacts = true;
      p.color = draw::ColorField::coordination;
      break;
    case SnapshotView::embedded:  // the arrows over plain pale disks, like the vortex view
      p.embedded = true;
      p.color = draw::ColorField::uniform;
      break;
    case SnapshotView::vortex:  // plain pale disks: the arrows carry the picture
      p.vortex = true;
      p.color = draw::ColorField::uniform;
      break;
    case SnapshotView::ratchet:  // the same: pale disks under the slip arrows
      p.ratchet = true;
      p.color = draw::ColorField::uniform;
      break;
    case SnapshotView::loop:
    case SnapshotView::gamma_p:
    case SnapshotView::sliding:
    case SnapshotView::mr_zeta:
    case SnapshotView::energy: p.disks = false; break;
  }
  return p;
}

const draw::plot::Frame* RenderedImage::plot(const std::string& name) const {
  for (const auto& [n, f] : plots)
    if (n == name) return &f;
  return nullptr;
}

namespace {

// ImGui with no window system (docs/building.md §6: no input queue in 1.86, so the state is
// set directly; the mouse is parked off-screen so nothing hovers).
class HeadlessImGui {
 public:
  HeadlessImGui(int w, int h) {
    IMGUI_CHECKVERSION();
    ctx_ = ImGui::CreateContext();
    ImGui::SetCurrentContext(ctx_);  // CreateContext makes it current only when none is
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.LogFilename = nullptr;
    io.DisplaySize = ImVec2(static_cast<float>(w), static_cast<float>(h));
    io.DisplayFramebufferScale = ImVec2(1, 1);
    io.DeltaTime = 1.0f / 60.0f;
    io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
    ImGui::StyleColorsLight();
    if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
      ImGui::DestroyContext();
      throw std::runtime_error("the ImGui OpenGL3 backend does not start on this context");
    }
  }
  ~HeadlessImGui() {
    ImGui::SetCurrentContext(ctx_);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(ctx_);
  }
  HeadlessImGui(const HeadlessImGui&) = delete;
  HeadlessImGui& operator=(const HeadlessImGui&) = delete;
  void new_frame() {
    ImGui::SetCurrentContext(ctx_);  // another renderer on this thread may have made its own current
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
  }
  void render() {
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  }

 private:
  ImGuiContext* ctx_ = nullptr;
};

// A scene view in the rectangle [x0,y0]-[x1,y1]: a caption strip on top
// (wrapped when narrow), the box fitted below it, the legends in a strip at the
// bottom (side by side when they fit, else stacked).
void scene_panel(draw::Renderer& renderer, const ViewData& d, const draw::DrawParams& p, float x0, float y0, float x1,
                 float y1, int fb_w, int fb_h, RenderedImage& img) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  std::string caption = d.title.empty() ? "" : d.title + "   ";
  caption = draw::wrap_fields(caption + draw::snapshot_caption(d.snapshot), x1 - x0 - 16);
  const float cap_h = ImGui::CalcTextSize(caption.c_str()).y + 10;
  // The legends' sizes before drawing: they depend on the force scale and
  // the vortex magnification, both cheap to compute here.
  draw::DrawResult pre;
  pre.force_ref = draw::force_reference(d.snapshot, p);
  if (p.vortex) {
    pre.vortex = draw::vortex_field(d.snapshot, p);
    pre.cells = draw::vortex_cells_of(d.snapshot);
  }
  if (p.embedded) pre.embedded = draw::embedded_arrows(d.snapshot, p, 1.0);
  if (p.ratchet) pre.ratchet = draw::ratchet_arrows(d.snapshot, p, 1.0);
  const bool legend = p.disks && p.color != draw::ColorField::uniform;
  const float color_w = legend ? std::clamp(0.4f * (x1 - x0), 160.0f, 300.0f) : 0.0f;
  const float color_h = legend ? draw::color_legend_height() : 0.0f;
  const ImVec2 lines = draw::line_legend_size(p, pre);
  const bool stacked = legend && lines.x > 0 && 6 + color_w + 10 + lines.x > x1 - x0 - 6;
  const float leg_h = (legend || lines.x > 0) ? (stacked ? color_h + 6 + lines.y : std::max(color_h, lines.y)) + 8 : 0;
  const float lab_h = p.walls && p.wall_labels ? draw::wall_label_height() : 0.0f;
  img.scene_view = draw::ViewTransform::fit(d.snapshot.box_w, d.snapshot.box_h, x0, y0 + cap_h + lab_h, x1 - x0,
                                            y1 - y0 - cap_h - leg_h - 2 * lab_h, 10.0);
  draw::DrawParams q = p;
  q.clear = false;  // the frame was cleared once, with the same background
  img.result = renderer.draw(d.snapshot, q, img.scene_view, fb_w, fb_h);
  img.has_scene = true;
  img.params = p;
  if (p.walls && p.wall_labels) draw::draw_wall_labels(dl, d.snapshot, img.scene_view);
  draw::draw_text_box(dl, ImVec2(x0 + 4, y0 + 3), caption);
  float ly = y1 - leg_h + 4, lx = x0 + 6;
  if (legend) {
    draw::draw_color_legend(dl, ImVec2(lx, ly), color_w, img.result.scale);
    if (stacked) ly += color_h + 6;
    else lx += color_w + 10;
  }
  if (lines.x > 0) draw::draw_line_legend(dl, ImVec2(lx, ly), p, img.result);
}

void plot_panel(const std::string& name, const draw::plot::Axes& axes, const std::vector<draw::plot::Series>& series,
                ImVec2 p0, ImVec2 p1, RenderedImage& img) {
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  img.plots.emplace_back(name, draw::plot::draw_plot(dl, p0, p1, axes, series));
}

}  // namespace

struct OffscreenRenderer::Impl {
  // Destroyed in reverse order: ImGui and the GL objects before the context.
  OsmesaContext gl;
  draw::Renderer renderer;
  HeadlessImGui imgui;
  std::string gl_renderer;
  Impl(int w, int h) : gl(w, h), renderer(), imgui(w, h), gl_renderer(draw::gl_renderer_string()) {}
  // The GL objects are deleted in this context, whichever was made current since.
  ~Impl() {
    try {
      gl.make_current();
    } catch (...) {
    }
  }
};

OffscreenRenderer::OffscreenRenderer(int w, int h) : impl_(std::make_unique<Impl>(w, h)) {}
OffscreenRenderer::~OffscreenRenderer() = default;
int OffscreenRenderer::width() const { return impl_->gl.width(); }
int OffscreenRenderer::height() const { return impl_->gl.height(); }

RenderedImage OffscreenRenderer::render(const ViewData& d, SnapshotView view, const draw::DrawParams& p) {
  const int w = impl_->gl.width(), h = impl_->gl.height();
  draw::Renderer& renderer = impl_->renderer;
  RenderedImage img;
  img.width = w;
  img.height = h;
  img.gl_renderer = impl_->gl_renderer;
  {
    impl_->gl.make_current();  // cheap; another context may be current on this thread
    HeadlessImGui& imgui = impl_->imgui;
    imgui.new_frame();
    draw::clear_framebuffer(p.background, w, h);
    const float W = static_cast<float>(w), H = static_cast<float>(h);
    namespace pl = draw::plot;
    switch (view) {
      case SnapshotView::disks:
      case SnapshotView::contacts:
      case SnapshotView::embedded:
      case SnapshotView::vortex:
      case SnapshotView::ratchet: scene_panel(renderer, d, p, 0, 0, W, H, w, h, img); break;
      case SnapshotView::loop:
        plot_panel("loop", pl::loop_axes(), pl::loop_series(d.series, d.cycles, d.period), ImVec2(0, 0), ImVec2(W, H),
                   img);
        break;
      case SnapshotView::gamma_p:
        plot_panel("gamma_p", pl::gamma_p_axes(), pl::gamma_p_series(d.cycles), ImVec2(0, 0), ImVec2(W, H), img);
        break;
      case SnapshotView::sliding:
        plot_panel("sliding", pl::sliding_axes(d.period), pl::sliding_series(d.series, d.period), ImVec2(0, 0),
                   ImVec2(W, H), img);
        break;
      case SnapshotView::mr_zeta: {
        const float cy = std::floor(0.5f * H);
        plot_panel("m_r", pl::m_r_axes(), pl::m_r_series(d.cycles), ImVec2(0, 0), ImVec2(W, cy), img);
        plot_panel("zeta", pl::zeta_axes(), pl::zeta_series(d.cycles), ImVec2(0, cy), ImVec2(W, H), img);
        break;
      }
      case SnapshotView::energy:
        plot_panel("energy", pl::energy_axes(), pl::energy_series(d.cycles), ImVec2(0, 0), ImVec2(W, H), img);
        break;
      case SnapshotView::dashboard: {
        // The scene on the left; on the right three rows of two plots: the
        // loop and gamma_P, the sliding fraction and the energy ledger, M_R and zeta.
        const float split = std::floor(W * 0.5f);
        scene_panel(renderer, d, p, 0, 0, split, H, w, h, img);
        const float cx = std::floor(split + 0.5f * (W - split));
        const float r1 = std::floor(0.4f * H), r2 = std::floor(0.7f * H);
        plot_panel("loop", pl::loop_axes(), pl::loop_series(d.series, d.cycles, d.period), ImVec2(split, 0),
                   ImVec2(cx, r1), img);
        plot_panel("gamma_p", pl::gamma_p_axes(), pl::gamma_p_series(d.cycles), ImVec2(cx, 0), ImVec2(W, r1), img);
        plot_panel("sliding", pl::sliding_axes(d.period), pl::sliding_series(d.series, d.period), ImVec2(split, r1),
                   ImVec2(cx, r2), img);
        plot_panel("energy", pl::energy_axes(), pl::energy_series(d.cycles), ImVec2(cx, r1), ImVec2(W, r2), img);
        plot_panel("m_r", pl::m_r_axes(), pl::m_r_series(d.cycles), ImVec2(split, r2), ImVec2(cx, H), img);
        plot_panel("zeta", pl::zeta_axes(), pl::zeta_series(d.cycles), ImVec2(cx, r2), ImVec2(W, H), img);
        // Hairlines between the panels.
        ImDrawList* dl = ImGui::GetBackgroundDrawList();
        const ImU32 sep = IM_COL32(170, 170, 170, 255);
        dl->AddLine(ImVec2(split + 0.5f, 0), ImVec2(split + 0.5f, H), sep);
        dl->AddLine(ImVec2(cx + 0.5f, 0), ImVec2(cx + 0.5f, H), sep);
        dl->AddLine(ImVec2(split, r1 + 0.5f), ImVec2(W, r1 + 0.5f), sep);
        dl->AddLine(ImVec2(split, r2 + 0.5f), ImVec2(W, r2 + 0.5f), sep);
        break;
      }
    }
    imgui.render();
    img.rgb = impl_->gl.read_rgb();
  }
  return img;
}

RenderedImage OffscreenRenderer::render_custom(const std::function<void(draw::Renderer&, RenderedImage&)>& compose) {
  RenderedImage img;
  img.width = impl_->gl.width();
  img.height = impl_->gl.height();
  img.gl_renderer = impl_->gl_renderer;
  impl_->gl.make_current();
  impl_->imgui.new_frame();
  draw::clear_framebuffer(draw::Rgba{1, 1, 1, 1}, img.width, img.height);
  compose(impl_->renderer, img);
  impl_->imgui.render();
  img.rgb = impl_->gl.read_rgb();
  return img;
}

bool is_scene_view(SnapshotView v) {
  return v == SnapshotView::disks || v == SnapshotView::contacts || v == SnapshotView::embedded ||
         v == SnapshotView::vortex || v == SnapshotView::ratchet;
}

RenderedImage render_pair_offscreen(const ViewData& a, const ViewData& b, SnapshotView view, int w, int h,
                                    const draw::DrawParams& p) {
  if (!is_scene_view(view)) throw std::invalid_argument(std::string("a pair is drawn in scene views, not ") + to_string(view));
  OffscreenRenderer r(w, h);
  return r.render_custom([&](draw::Renderer& renderer, RenderedImage& img) {
    const float W = static_cast<float>(w), H = static_cast<float>(h), split = std::floor(0.5f * W);
    draw::clear_framebuffer(p.background, w, h);
    scene_panel(renderer, a, p, 0, 0, split, H, w, h, img);
    scene_panel(renderer, b, p, split, 0, W, H, w, h, img);
    ImGui::GetBackgroundDrawList()->AddLine(ImVec2(split + 0.5f, 0), ImVec2(split + 0.5f, H), IM_COL32(170, 170, 170, 255));
  });
}

RenderedImage render_offscreen(const ViewData& d, SnapshotView view, int w, int h, const draw::DrawParams& p) {
  OffscreenRenderer r(w, h);
  return r.render(d, view, p);
}

}  // namespace ratchet

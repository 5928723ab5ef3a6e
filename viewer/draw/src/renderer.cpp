#include "ratchet/draw/renderer.h"

#include <glad/gl.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ratchet::draw {

namespace {

// Disks: a unit quad per instance; the fragment shader keeps the inside of the
// circle with a one-pixel antialiased rim, darkens an outline (touching disks
// stay distinguishable) and draws a spoke at angle phi that shows rotation.
// The spoke starts at 0.4 R so that the pixel at the centre has the fill colour.
constexpr const char* kDiskVs = R"(#version 330 core
layout(location = 0) in vec2 a_corner;
layout(location = 1) in vec4 a_disk;   // x, y, r (m), phi (rad)
layout(location = 2) in vec4 a_color;
uniform vec2 u_center;                 // world point at the viewport centre
uniform vec2 u_ndc_per_m;
uniform float u_px_per_m;
out vec2 v_local;
out vec4 v_color;
flat out float v_r_px;
flat out float v_phi;
void main() {
  float r_px = a_disk.z * u_px_per_m;
  float grow = 1.0 + 1.0 / max(r_px, 0.5);  // room for the antialiased rim
  v_local = a_corner * grow;
  v_color = a_color;
  v_r_px = r_px;
  v_phi = a_disk.w;
  vec2 w = a_disk.xy + a_corner * (grow * a_disk.z);
  gl_Position = vec4((w - u_center) * u_ndc_per_m, 0.0, 1.0);
}
)";

constexpr const char* kDiskFs = R"(#version 330 core
in vec2 v_local;
in vec4 v_color;
flat in float v_r_px;
flat in float v_phi;
uniform float u_outline_px;
uniform int u_marker;
out vec4 o_color;
void main() {
  float d = length(v_local);
  float inside_px = (1.0 - d) * v_r_px;          // distance to the rim, pixels
  float alpha = clamp(inside_px + 0.5, 0.0, 1.0);
  if (alpha <= 0.0) discard;
  float dark = 0.0;
  if (v_r_px >= 3.0) dark = clamp(u_outline_px + 0.5 - inside_px, 0.0, 1.0);
  if (u_marker != 0 && v_r_px >= 5.0) {
    vec2 dir = vec2(cos(v_phi), sin(v_phi));
    float along = dot(v_local, dir);
    float across_px = abs(v_local.x * dir.y - v_local.y * dir.x) * v_r_px;
    if (along > 0.4) dark = max(dark, 0.8 * clamp(1.0 - across_px, 0.0, 1.0));
  }
  o_color = vec4(mix(v_color.rgb, v_color.rgb * 0.5, dark), v_color.a * alpha);
}
)";

// Segments: a quad around each segment, expanded in pixel space so that the
// width is in pixels whatever the zoom; square caps (half a width past each
// end) close the joints of arrow heads; one antialiased pixel across.
constexpr const char* kSegmentVs = R"(#version 330 core
layout(location = 0) in vec2 a_corner;  // x: 0 at p0, 1 at p1; y: -1 .. 1 across
layout(location = 1) in vec4 a_seg;     // x0, y0, x1, y1 (m)
layout(location = 2) in float a_width;  // pixels
layout(location = 3) in vec4 a_color;
uniform vec2 u_center;
uniform vec2 u_ndc_per_m;
uniform vec2 u_viewport_px;
out vec4 v_color;
out float v_across;
flat out float v_half;
void main() {
  vec2 to_px = 0.5 * u_viewport_px;
  vec2 p0 = (a_seg.xy - u_center) * u_ndc_per_m * to_px;
  vec2 p1 = (a_seg.zw - u_center) * u_ndc_per_m * to_px;
  vec2 d = p1 - p0;
  float len = length(d);
  vec2 t = len > 1e-4 ? d / len : vec2(1.0, 0.0);
  vec2 n = vec2(-t.y, t.x);
  float half_w = 0.5 * a_width;
  float ext = half_w + 1.0;
  vec2 p = mix(p0, p1, a_corner.x) + t * ((2.0 * a_corner.x - 1.0) * half_w) + n * (a_corner.y * ext);
  v_color = a_color;
  v_across = a_corner.y * ext;
  v_half = half_w;
  gl_Position = vec4(p / to_px, 0.0, 1.0);
}
)";

constexpr const char* kSegmentFs = R"(#version 330 core
in vec4 v_color;
in float v_across;
flat in float v_half;
out vec4 o_color;
void main() {
  float alpha = clamp(v_half + 0.5 - abs(v_across), 0.0, 1.0);
  if (alpha <= 0.0) discard;
  o_color = vec4(v_color.rgb, v_color.a * alpha);
}
)";

GLuint compile(GLenum type, const char* src, const char* name) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    throw std::runtime_error(std::string("renderer: the ") + name + " shader does not compile: " + log);
  }
  return s;
}

GLuint link(const char* vs, const char* fs, const char* name) {
  const GLuint v = compile(GL_VERTEX_SHADER, vs, name), f = compile(GL_FRAGMENT_SHADER, fs, name);
  const GLuint p = glCreateProgram();
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    glDeleteProgram(p);
    throw std::runtime_error(std::string("renderer: the ") + name + " program does not link: " + log);
  }
  return p;
}

}  // namespace

// Each disk and each segment is a quad of four vertices that carry the
// instance's data, drawn as one indexed triangle list (one draw call per
// layer). Not instancing: llvmpipe runs its vertex pipeline per instance; on
// 4000 disks with 8000 contacts the viewer's UI thread spent 4.8 ms of CPU a
// frame with instancing and 3.7 ms with the list, and the lines alone drawn
// offscreen took 6.9-19 ms instanced against 4.0-7.8 ms as a list on the
// (noisy) 2-core machine; docs/performance.md. The two triangles of a quad
// are the ones the strip 0 1 2 3 made, in the same order, so the pictures are
// bit-identical.
struct DiskVertex {
  float cx, cy;  // corner, -1 .. 1
  DiskInstance d;
};
struct SegmentVertex {
  float cx, cy;  // x: 0 at p0, 1 at p1; y: -1 .. 1 across
  SegmentInstance s;
};
constexpr float kDiskCorners[4][2] = {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
constexpr float kSegmentCorners[4][2] = {{0, -1}, {1, -1}, {0, 1}, {1, 1}};

struct Renderer::Gl {
  GLuint disk_prog = 0, seg_prog = 0;
  GLuint disk_vao = 0, seg_vao = 0;
  GLuint disk_vbo = 0, seg_vbo = 0, ibo = 0;
  GLint d_center = -1, d_ndc = -1, d_px = -1, d_outline = -1, d_marker = -1;
  GLint s_center = -1, s_ndc = -1, s_viewport = -1;
  std::size_t quads_indexed = 0;  // quads the index buffer holds
  // Kept between frames: no allocation per frame once they are large enough.
  std::vector<DiskVertex> disk_vertices;
  std::vector<SegmentVertex> segment_vertices;
  std::vector<std::uint32_t> indices;

  // Index buffer of `n` quads (0 1 2, 2 1 3 per quad), shared by both VAOs.
  void ensure_indices(std::size_t n) {
    if (n <= quads_indexed) return;
    std::size_t cap = std::max<std::size_t>(1024, quads_indexed);
    while (cap < n) cap *= 2;
    indices.resize(cap * 6);
    for (std::size_t q = 0; q < cap; ++q) {
      const auto b = static_cast<std::uint32_t>(4 * q);
      std::uint32_t* i = indices.data() + 6 * q;
      i[0] = b, i[1] = b + 1, i[2] = b + 2, i[3] = b + 2, i[4] = b + 1, i[5] = b + 3;
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
                 indices.data(), GL_STATIC_DRAW);
    indices.clear();
    indices.shrink_to_fit();
    quads_indexed = cap;
  }
};

Renderer::Renderer() : gl_(std::make_unique<Gl>()) {
  if (!glCreateShader) throw std::runtime_error("renderer: GL is not loaded (call ratchet::draw::load_gl first)");
  Gl& g = *gl_;
  g.disk_prog = link(kDiskVs, kDiskFs, "disk");
  g.seg_prog = link(kSegmentVs, kSegmentFs, "segment");
  g.d_center = glGetUniformLocation(g.disk_prog, "u_center");
  g.d_ndc = glGetUniformLocation(g.disk_prog, "u_ndc_per_m");
  g.d_px = glGetUniformLocation(g.disk_prog, "u_px_per_m");
  g.d_outline = glGetUniformLocation(g.disk_prog, "u_outline_px");
  g.d_marker = glGetUniformLocation(g.disk_prog, "u_marker");
  g.s_center = glGetUniformLocation(g.seg_prog, "u_center");
  g.s_ndc = glGetUniformLocation(g.seg_prog, "u_ndc_per_m");
  g.s_viewport = glGetUniformLocation(g.seg_prog, "u_viewport_px");

  glGenVertexArrays(1, &g.disk_vao);
  glGenVertexArrays(1, &g.seg_vao);
  GLuint b[3];
  glGenBuffers(3, b);
  g.disk_vbo = b[0], g.seg_vbo = b[1], g.ibo = b[2];
  auto offset = [](std::size_t o) { return reinterpret_cast<void*>(o); };

  glBindVertexArray(g.disk_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.disk_vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);  // part of the VAO's state
  constexpr auto ds = static_cast<GLsizei>(sizeof(DiskVertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, ds, offset(offsetof(DiskVertex, cx)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, ds, offset(offsetof(DiskVertex, d) + offsetof(DiskInstance, x)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, ds,
                        offset(offsetof(DiskVertex, d) + offsetof(DiskInstance, color)));

  glBindVertexArray(g.seg_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.seg_vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  constexpr auto ss = static_cast<GLsizei>(sizeof(SegmentVertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, ss, offset(offsetof(SegmentVertex, cx)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, ss,
                        offset(offsetof(SegmentVertex, s) + offsetof(SegmentInstance, x0)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, ss,
                        offset(offsetof(SegmentVertex, s) + offsetof(SegmentInstance, width_px)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, ss,
                        offset(offsetof(SegmentVertex, s) + offsetof(SegmentInstance, color)));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
}

Renderer::~Renderer() {
  if (!gl_ || !glDeleteProgram) return;
  Gl& g = *gl_;
  glDeleteProgram(g.disk_prog);
  glDeleteProgram(g.seg_prog);
  glDeleteVertexArrays(1, &g.disk_vao);
  glDeleteVertexArrays(1, &g.seg_vao);
  const GLuint b[3] = {g.disk_vbo, g.seg_vbo, g.ibo};
  glDeleteBuffers(3, b);
}

namespace {

// Viewport and scissor in GL's bottom-up convention from the view's top-left one.
void set_viewport(const ViewTransform& v, int fb_h) {
  const auto x = static_cast<GLint>(v.vx), w = static_cast<GLsizei>(v.vw), h = static_cast<GLsizei>(v.vh);
  const auto y = static_cast<GLint>(fb_h - static_cast<int>(v.vy) - static_cast<int>(v.vh));
  glViewport(x, y, w, h);
  glEnable(GL_SCISSOR_TEST);
  glScissor(x, y, w, h);
}

void restore_viewport(int fb_w, int fb_h) {
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, fb_w, fb_h);
}

void blend_on() {
  glEnable(GL_BLEND);
  glBlendEquation(GL_FUNC_ADD);
  // Colour blends over; alpha accumulates towards opaque (the PNG stays opaque).
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
}

}  // namespace

void Renderer::draw_disks(const std::vector<DiskInstance>& disks, const DrawParams& p, const ViewTransform& v,
                          int fb_w, int fb_h) {
  if (disks.empty()) return;
  Gl& g = *gl_;
  set_viewport(v, fb_h);
  blend_on();
  glUseProgram(g.disk_prog);
  glUniform2f(g.d_center, static_cast<float>(v.cx), static_cast<float>(v.cy));
  glUniform2f(g.d_ndc, static_cast<float>(2.0 * v.scale / v.vw), static_cast<float>(2.0 * v.scale / v.vh));
  glUniform1f(g.d_px, static_cast<float>(v.scale));
  glUniform1f(g.d_outline, p.outline_px);
  glUniform1i(g.d_marker, p.rotation_marker ? 1 : 0);
  auto& vx = g.disk_vertices;
  vx.resize(4 * disks.size());
  for (std::size_t k = 0; k < disks.size(); ++k)
    for (int c = 0; c < 4; ++c) vx[4 * k + c] = DiskVertex{kDiskCorners[c][0], kDiskCorners[c][1], disks[k]};
  glBindVertexArray(g.disk_vao);
  g.ensure_indices(disks.size());
  glBindBuffer(GL_ARRAY_BUFFER, g.disk_vbo);
  // Orphan and refill: the snapshot changes every frame.
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vx.size() * sizeof(DiskVertex)), vx.data(), GL_STREAM_DRAW);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(6 * disks.size()), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
  glUseProgram(0);
  restore_viewport(fb_w, fb_h);
}

void Renderer::draw_segments(const std::vector<SegmentInstance>& segs, const ViewTransform& v, int fb_w, int fb_h) {
  if (segs.empty()) return;
  Gl& g = *gl_;
  set_viewport(v, fb_h);
  blend_on();
  glUseProgram(g.seg_prog);
  glUniform2f(g.s_center, static_cast<float>(v.cx), static_cast<float>(v.cy));
  glUniform2f(g.s_ndc, static_cast<float>(2.0 * v.scale / v.vw), static_cast<float>(2.0 * v.scale / v.vh));
  glUniform2f(g.s_viewport, static_cast<float>(v.vw), static_cast<float>(v.vh));
  auto& vx = g.segment_vertices;
  vx.resize(4 * segs.size());
  for (std::size_t k = 0; k < segs.size(); ++k)
    for (int c = 0; c < 4; ++c) vx[4 * k + c] = SegmentVertex{kSegmentCorners[c][0], kSegmentCorners[c][1], segs[k]};
  glBindVertexArray(g.seg_vao);
  g.ensure_indices(segs.size());
  glBindBuffer(GL_ARRAY_BUFFER, g.seg_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vx.size() * sizeof(SegmentVertex)), vx.data(),
               GL_STREAM_DRAW);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(6 * segs.size()), GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
  glUseProgram(0);
  restore_viewport(fb_w, fb_h);
}

void clear_framebuffer(const Rgba& c, int fb_w, int fb_h) {
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, fb_w, fb_h);
  glClearColor(c.r, c.g, c.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

DrawResult Renderer::draw(const Snapshot& s, const DrawParams& p, const ViewTransform& v, int fb_w, int fb_h) {
  DrawResult r;
  if (p.clear) {
    set_viewport(v, fb_h);
    glClearColor(p.background.r, p.background.g, p.background.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    restore_viewport(fb_w, fb_h);
  }
  // The vortex cells, found once for every layer that needs them.
  const bool need_cells = (p.vortex && (p.vorticity_shading || p.vortex_cells)) ||
                          (p.disks && p.color == ColorField::vorticity);
  if (need_cells) r.cells = vortex_cells_of(s);
  r.scale = color_scale(s, p, r.cells.get());
  if (p.disks) {
    const auto disks = disk_instances(s, p, r.scale, r.cells.get());
    draw_disks(disks, p, v, fb_w, fb_h);
    r.disks = static_cast<int>(std::min(disks.size(), s.x.size()));  // disks, not the rattlers' inner rings
  }
  std::vector<SegmentInstance> segs;
  if (p.contacts) {
    segs = contact_segments(s, p);
    r.force_ref = force_reference(s, p);
  }
  if (p.vortex && r.cells) {  // under the arrows
    if (p.vorticity_shading) {
      r.omega_max = vorticity_range(*r.cells, p.quantile);
      const auto shade = vorticity_shading(*r.cells, p, v.scale, r.omega_max);
      segs.insert(segs.begin(), shade.begin(), shade.end());
    }
    if (p.vortex_cells) {
      const auto rings = cell_outlines(*r.cells, p);
      segs.insert(segs.end(), rings.begin(), rings.end());
    }
  }
  if (p.vortex) {
    VortexField f = vortex_field(s, p);
    const auto arrows = vortex_arrows(s, f, p, v.scale);
    segs.insert(segs.end(), arrows.begin(), arrows.end());
    f.ux.clear();
    f.uy.clear();
    r.vortex = std::move(f);
  }
  if (p.embedded) {
    EmbeddedArrows a = embedded_arrows(s, p, v.scale);
    segs.insert(segs.end(), a.segments.begin(), a.segments.end());
    a.segments.clear();
    r.embedded = std::move(a);
  }
  if (p.ratchet) {
    RatchetArrows a = ratchet_arrows(s, p, v.scale);
    segs.insert(segs.end(), a.segments.begin(), a.segments.end());
    a.segments.clear();
    r.ratchet = std::move(a);
  }
  if (p.walls) {
    const auto w = wall_segments(s, p);
    segs.insert(segs.end(), w.begin(), w.end());
  }
  draw_segments(segs, v, fb_w, fb_h);  // one instanced call for every line of the picture
  r.segments = static_cast<int>(segs.size());
  return r;
}

}  // namespace ratchet::draw

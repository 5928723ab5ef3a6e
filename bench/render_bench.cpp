// ratchet-render-bench CHECKPOINT|RUN_DIR [--size WxH] [--frames N] [--default-malloc]: where the
// scene view's frame time goes, on OSMesa (llvmpipe), without a window. Each
// variant draws the snapshot N times into a WxH framebuffer (the scene fitted
// to all of it), glFinish after each frame, and prints the median ms: the
// full contacts view, then with one layer or feature removed at a time. The
// CPU part (instance arrays) is timed separately. See docs/performance.md.
#include <glad/gl.h>
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "osmesa_context.h"
#include "ratchet/draw/geometry.h"
#include "ratchet/draw/renderer.h"
#include "snapshot_cmd.h"

using namespace ratchet;
using Clock = std::chrono::steady_clock;

namespace {
double median_ms(int n, const std::function<void()>& f) {
  std::vector<double> t;
  for (int k = 0; k < n; ++k) {
    const auto t0 = Clock::now();
    f();
    t.push_back(1e3 * std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
  return t[t.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ratchet-render-bench: the scene view's frame time by layer (OSMesa)"};
  std::string input, size = "1280x800";
  int frames = 30;
  app.add_option("input", input, "checkpoint or run directory")->required();
  app.add_option("--size", size, "framebuffer WxH (default 1280x800, the viewer's window)");
  app.add_option("--frames", frames, "frames per variant (median reported)")->check(CLI::PositiveNumber);
  bool default_malloc = false;
  app.add_flag("--default-malloc", default_malloc, "keep glibc's heap trimming (the viewer turns it off)");
  CLI11_PARSE(app, argc, argv);
  if (!default_malloc) {  // as ratchet-viewer does (viewer/app/main.cpp)
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 128 << 20);
  }
  try {
    int w = 0, h = 0;
    parse_size(size, w, h);
    SnapshotOptions o;
    o.input = input;
    o.quiet = true;
    const ViewData d = load_view_data(o, ViewNeeds{});
    const Snapshot& s = d.snapshot;
    OsmesaContext gl(w, h);
    draw::Renderer renderer;
    // The viewer's scene area at 1280x800 is about 500x770 px; here the whole
    // framebuffer, fitted (a worst case in pixels).
    const draw::ViewTransform view = draw::ViewTransform::fit(s.box_w, s.box_h, 0, 0, w, h, 10.0);
    std::printf("%zu disks, %zu contacts, %dx%d framebuffer, %.1f px per mean diameter, %s\n", s.x.size(),
                s.contacts.size(), w, h, view.scale * 2.0 * s.r[0], draw::gl_renderer_string());
    auto frame = [&](const draw::DrawParams& p) {
      return [&, p] {
        draw::clear_framebuffer(p.background, w, h);
        draw::DrawParams q = p;
        q.clear = false;
        renderer.draw(s, q, view, w, h);
        glFinish();
      };
    };
    draw::DrawParams base;
    base.contacts = true;
    base.color = draw::ColorField::coordination;
    struct Variant {
      const char* name;
      std::function<void(draw::DrawParams&)> edit;
    };
    const std::vector<Variant> variants = {
        {"contacts view (disks + contacts + walls)", [](draw::DrawParams&) {}},
        {"  without contacts", [](draw::DrawParams& p) { p.contacts = false; }},
        {"  without disks", [](draw::DrawParams& p) { p.disks = false; }},
        {"  without rotation spokes", [](draw::DrawParams& p) { p.rotation_marker = false; }},
        {"  without outlines and spokes", [](draw::DrawParams& p) { p.rotation_marker = false, p.outline_px = 0; }},
        {"  contact widths at most 2 px", [](draw::DrawParams& p) { p.force_width_max_px = 2.0f; }},
        {"clear only", [](draw::DrawParams& p) { p.disks = false, p.contacts = false, p.walls = false; }},
    };
    for (const auto& v : variants) {
      draw::DrawParams p = base;
      v.edit(p);
      frame(p)();  // warm up (shader variants, buffers)
      std::printf("%-45s %7.2f ms\n", v.name, median_ms(frames, frame(p)));
    }
    {  // The two layers of the contacts view timed apart (glFinish between them).
      draw::DrawParams p = base;
      p.clear = false;
      const draw::ColorScale sc = draw::color_scale(s, p);
      const auto disks = draw::disk_instances(s, p, sc);
      auto segs = draw::contact_segments(s, p);
      const auto walls = draw::wall_segments(s, p);
      segs.insert(segs.end(), walls.begin(), walls.end());
      // Interleaved, so that the machine's load drifts the same for both.
      std::vector<double> ta, td, ts;
      auto ms = [](Clock::time_point a, Clock::time_point b) {
        return 1e3 * std::chrono::duration<double>(b - a).count();
      };
      for (int k = 0; k < frames; ++k) {
        draw::clear_framebuffer(p.background, w, h);
        glFinish();
        auto t0 = Clock::now();
        renderer.draw_disks(disks, p, view, w, h);
        renderer.draw_segments(segs, view, w, h);
        glFinish();
        ta.push_back(ms(t0, Clock::now()));

        draw::clear_framebuffer(p.background, w, h);
        glFinish();
        t0 = Clock::now();
        renderer.draw_disks(disks, p, view, w, h);
        glFinish();
        const auto t1 = Clock::now();
        renderer.draw_segments(segs, view, w, h);
        glFinish();
        td.push_back(ms(t0, t1));
        ts.push_back(ms(t1, Clock::now()));
      }
      auto med = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      std::printf("%-45s %7.2f ms\n", "  its disks and lines, one after the other", med(ta));
      std::printf("%-45s %7.2f ms + %.2f ms\n", "  the same with a glFinish between", med(td), med(ts));
    }
    // The CPU half alone.
    const draw::ColorScale scale = draw::color_scale(s, base);
    std::printf("%-45s %7.2f ms\n", "CPU: disk instances", median_ms(frames, [&] {
                  volatile auto n = draw::disk_instances(s, base, scale).size();
                  (void)n;
                }));
    std::printf("%-45s %7.2f ms\n", "CPU: contact segments", median_ms(frames, [&] {
                  volatile auto n = draw::contact_segments(s, base).size();
                  (void)n;
                }));
    std::printf("%-45s %7.2f ms\n", "CPU: colour scale (coordination)", median_ms(frames, [&] {
                  volatile auto n = draw::color_scale(s, base).lo;
                  (void)n;
                }));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

// ratchet-viewer [SCENE|CHECKPOINT|RUN_DIR]: the desktop program. A GLFW
// window with a GL 3.3 core context, Dear ImGui panels, the engine in its own
// thread (engine_thread.h), the scene drawn by the one renderer.
//
// Scripted mode for tests (under xvfb-run -a): --frames N renders N frames
// once the first snapshot is on screen, --screenshot FILE then writes the
// window's picture, and the program exits (non-zero if it never got a
// snapshot within --timeout seconds or could not write the file).
// --report-fps then prints the median frame time of those N frames, and where
// it went (bench/viewer_fps.sh).
#include <glad/gl.h>  // before GLFW; GLFW_INCLUDE_NONE keeps the system GL header out
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <malloc.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>
#include <unistd.h>

#include "cli_args.h"
#include "exit_codes.h"

#include "app.h"
#include "ratchet/draw/gl_loader.h"
#include "ratchet/draw/png.h"
#include "ratchet/draw/renderer.h"

using namespace ratchet;

namespace {
void glfw_error(int code, const char* what) { std::fprintf(stderr, "GLFW error %d: %s\n", code, what); }

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// CPU time (user + system, ms) of this process's threads by kind: "engine"
// (the engine thread names itself), "llvmpipe" (Mesa's rasterizer threads),
// "ui" (the main thread) and "other", from /proc/self/task.
std::map<std::string, double> thread_cpu_ms() {
  std::map<std::string, double> out;
  const double tick_ms = 1e3 / static_cast<double>(sysconf(_SC_CLK_TCK));
  const std::string self = std::to_string(getpid());
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/self/task", ec)) {
    std::ifstream f(e.path() / "stat");
    std::string line;
    if (!std::getline(f, line)) continue;
    const auto open = line.find('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    const std::string comm = line.substr(open + 1, close - open - 1);
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    double utime = 0, stime = 0;
    for (int k = 3; k <= 15 && rest >> field; ++k) {  // fields 14 and 15: utime, stime
      if (k == 14) utime = std::stod(field);
      if (k == 15) stime = std::stod(field);
    }
    const std::string kind = e.path().filename() == self         ? "ui"
                             : comm == "engine"                  ? "engine"
                             : comm.rfind("llvmpipe", 0) == 0    ? "llvmpipe"
                                                                 : "other";
    out[kind] += (utime + stime) * tick_ms;
  }
  return out;
}

// Frame times of the scripted frames, by phase, in ms.
struct FrameTimes {
  std::vector<double> total, ui, imgui, swap;
  static double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  }
};
}  // namespace

int main(int argc, char** argv) {
  // Every frame allocates and frees a few MB (llvmpipe's binned scene and
  // vertex storage, the engine's snapshots). With glibc's default trimming
  // the heap is handed back and faulted in again each frame: a 4000-disk
  // frame took 36 ms with it, 25 ms without (docs/performance.md). Keep it.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  CLI::App cli{"ratchet-viewer: watch and steer a Ratchet run", "ratchet-viewer"};
  viewer::AppOptions o;
  double timeout = 120.0;
  bool report_fps = false;
  cli.add_option("--hover-disk", o.hover_disk, "scripted: rest the pointer on this disk (the tooltip is printed)");
  cli.add_option("input", o.input, "scene file or shipped name, checkpoint, or run directory (default: the default scene)");
  cli.add_option("--frames", o.frames, "scripted: frames to render once a snapshot is shown, then exit")
      ->check(CLI::PositiveNumber);
  cli.add_option("--screenshot", o.screenshot, "scripted: PNG written after the last frame");
  cli.add_option("--timeout", timeout, "scripted: seconds to wait for the first snapshot")->check(CLI::PositiveNumber);
  cli.add_flag("--report-fps", report_fps, "scripted: print the median frame time of the --frames frames");
  cli.add_flag("--run", o.run, "start running (checkpoints otherwise open paused)");
  cli.add_flag("--paused", o.paused, "stay paused after preparing a new sample");
  cli.add_option("--compare", o.compare,
                 "KEY=VALUE: two runs of one prepared sample, A the scene and B with this key, side by side "
                 "(or compare_laws: the default scene under the classic and the objective law)");
  cli.add_flag("--free-running", o.free_running, "compare mode: the two engines not in lock step by cycle phase");
  cli.add_flag("--difference", o.difference, "compare mode: one canvas, the displacement of B minus A");
  // The panels, plots and status bar fit whole from 1280x800 up (at 1280x720
  // the energy legend is cut): smaller windows are refused, not drawn cut.
  constexpr int kMinWidth = 1280, kMinHeight = 800;
  cli.add_option("--width", o.width, "window width (at least 1280)")->check(ratchet::whole_number(kMinWidth, 8192));
  cli.add_option("--height", o.height, "window height (at least 800)")->check(ratchet::whole_number(kMinHeight, 8192));
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return ratchet::parse_error_exit(cli, e);
  }
  const bool scripted = o.frames > 0;
  // A bad input stops here with ratchet run's message and exit code, before
  // any window opens (and not after --timeout in scripted mode).
  if (!o.input.empty()) {
    const int code = ratchet::with_exit_codes([&] {
      viewer::check_input(o.input);
      return 0;
    });
    if (code != 0) return code;
  }
  if (!o.screenshot.empty()) {
    try {
      draw::check_writable(o.screenshot);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 1;
    }
  }

  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) {
    std::fprintf(stderr, "error: GLFW cannot start (no display? run under `xvfb-run -a`, or use `ratchet snapshot`)\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "Ratchet viewer", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "error: no OpenGL 3.3 core window\n");
    glfwTerminate();
    return 1;
  }
  glfwSetWindowSizeLimits(window, kMinWidth, kMinHeight, GLFW_DONT_CARE, GLFW_DONT_CARE);
  glfwMakeContextCurrent(window);
  glfwSwapInterval(scripted ? 0 : 1);
  // Every GL call of ours and of the ImGui backend goes through glad, fed by
  // GLFW's loader (docs/building.md §2, §3).
  if (draw::load_gl(reinterpret_cast<draw::GetProcAddress>(&glfwGetProcAddress)) < 33) {
    std::fprintf(stderr, "error: the context does not provide OpenGL 3.3 core\n");
    return 1;
  }

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // a fixed layout: nothing to remember
  ImGui::StyleColorsLight();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int status = 0;
  {
    draw::Renderer renderer;
    // The second engine and the lock of the compare mode: idle threads otherwise.
    viewer::PhaseLock lock;
    viewer::EngineThread engine(&lock, 0), engine_b(&lock, 1);
    viewer::App app(engine, o, &engine_b, &lock);
    int shown = 0;
    const auto start = std::chrono::steady_clock::now();
    FrameTimes times;
    std::map<std::string, double> cpu0;
    while (!glfwWindowShouldClose(window)) {
      const auto t_frame = std::chrono::steady_clock::now();
      glfwPollEvents();
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      // Scripted: the Xvfb pointer sits mid-screen and would raise tooltips (docs/building.md §5).
      if (scripted) {
        float hx = 0, hy = 0;
        io.MousePos = o.hover_disk >= 0 && app.pixel_of_disk(o.hover_disk, hx, hy) ? ImVec2(hx, hy)
                                                                                  : ImVec2(-FLT_MAX, -FLT_MAX);
      }
      ImGui::NewFrame();
      app.update_from_engine();
      int fb_w = 0, fb_h = 0;
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      const float fb_scale = io.DisplaySize.x > 0 ? static_cast<float>(fb_w) / io.DisplaySize.x : 1.0f;
      draw::clear_framebuffer(draw::DrawParams{}.background, fb_w, fb_h);
      app.frame(renderer, fb_w, fb_h, fb_scale);
      const double t_ui = seconds_since(t_frame);
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      const double t_imgui = seconds_since(t_frame) - t_ui;

      std::string shot = app.take_screenshot_request();
      const bool last = scripted && app.has_snapshot() && ++shown >= o.frames;
      if (last && !o.screenshot.empty()) shot = o.screenshot;
      if (!shot.empty()) {
        std::vector<std::uint8_t> px(static_cast<std::size_t>(fb_w) * static_cast<std::size_t>(fb_h) * 3);
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadBuffer(GL_BACK);
        glReadPixels(0, 0, fb_w, fb_h, GL_RGB, GL_UNSIGNED_BYTE, px.data());
        app.save_screenshot(shot, fb_w, fb_h, std::move(px), /*wait=*/last);
        if (last) std::fprintf(stderr, "ratchet-viewer: wrote %s (%dx%d) after %d frames\n", shot.c_str(), fb_w, fb_h, shown);
      }
      const double t_before_swap = seconds_since(t_frame);
      glfwSwapBuffers(window);
      // The frames after the first snapshot, without the one that reads the screenshot back.
      if (report_fps && app.has_snapshot() && shot.empty()) {
        if (times.total.empty()) cpu0 = thread_cpu_ms();
        const double t = seconds_since(t_frame);
        times.total.push_back(1e3 * t);
        times.ui.push_back(1e3 * t_ui);
        times.imgui.push_back(1e3 * t_imgui);
        times.swap.push_back(1e3 * (t - t_before_swap));
      }
      if (last) break;
      if (scripted && !app.has_snapshot() &&
          std::chrono::steady_clock::now() - start > std::chrono::duration<double>(timeout)) {
        std::fprintf(stderr, "error: no snapshot within %.0f s\n", timeout);
        status = 1;
        break;
      }
      // Scripted: a run that fails before its first picture (no rest reached) ends it, as for ratchet run.
      if (scripted && !app.has_snapshot() && engine.frame().state == viewer::EngineState::failed) {
        std::fprintf(stderr, "error: %s\n", engine.frame().message.c_str());
        status = 3;
        break;
      }
    }
    if (report_fps && !times.total.empty()) {
      std::map<std::string, double> cpu = thread_cpu_ms();
      for (auto& [k, v] : cpu) v = (v - cpu0[k]) / static_cast<double>(times.total.size());
      const viewer::Frame& f = engine.frame();
      const double med = FrameTimes::quantile(times.total, 0.5);
      std::printf("ratchet-viewer: %zu frames, %zu disks, %zu contacts, %dx%d, %s: median frame %.1f ms (%.1f frames/s), "
                  "p10 %.1f ms, p90 %.1f ms; medians: UI and scene %.1f ms, ImGui draw %.1f ms, swap %.1f ms; "
                  "engine %s at %.4g steps/s\n",
                  times.total.size(), f.snapshot.x.size(), f.snapshot.contacts.size(), o.width, o.height,
                  reinterpret_cast<const char*>(glGetString(GL_RENDERER)), med, med > 0 ? 1e3 / med : 0.0,
                  FrameTimes::quantile(times.total, 0.1), FrameTimes::quantile(times.total, 0.9),
                  FrameTimes::quantile(times.ui, 0.5), FrameTimes::quantile(times.imgui, 0.5),
                  FrameTimes::quantile(times.swap, 0.5), to_string(f.state), f.steps_per_s);
      // CPU per frame, whatever else the machine runs (the X server's own share is not in it).
      std::printf("ratchet-viewer: CPU per frame: UI thread %.1f ms, llvmpipe threads %.1f ms, engine %.1f ms, "
                  "other %.1f ms\n", cpu["ui"], cpu["llvmpipe"], cpu["engine"], cpu["other"]);
    }
    if (scripted && o.hover_disk >= 0 && status == 0) {
      // The last frame's tooltip: the pick, the tooltip and the mouse path end to end.
      if (app.hovered_disk() == o.hover_disk) {
        std::printf("ratchet-viewer: tooltip over disk %d:\n%s\n", o.hover_disk, app.hover_text().c_str());
      } else {
        std::fprintf(stderr, "error: the pointer on disk %d raised %s\n", o.hover_disk,
                     app.hovered_disk() < 0 ? "no tooltip" : ("disk " + std::to_string(app.hovered_disk()) + "'s tooltip").c_str());
        status = 1;
      }
    }
    if (scripted && !o.compare.empty() && status == 0) {
      bool in_step = false;
      const std::string r = app.compare_report(&in_step);
      std::printf("ratchet-viewer: %s\n", r.empty() ? "compare: not running" : r.c_str());
      if (r.empty() || !in_step) status = 1;
    }
    if (scripted && !o.screenshot.empty() && status == 0) {
      std::FILE* f = std::fopen(o.screenshot.c_str(), "rb");
      if (!f) status = 1;
      else std::fclose(f);
    }
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return status;
}

// The viewer's UI, run on the UI thread only (ImGui's context is global,
// docs/building.md §8): panels (parameters, run control, presets, view, plots,
// status), the scene view with pan and zoom, screenshots. It reads frames
// from the engine thread and sends it commands; it never touches the
// Simulation.
#pragma once

#include <future>
#include <string>
#include <vector>

#include "engine_thread.h"
#include "ratchet/draw/draw_params.h"
#include "ratchet/draw/plots.h"
#include "ratchet/draw/renderer.h"
#include "ratchet/draw/view.h"

namespace ratchet::viewer {

struct AppOptions {
  std::string input;       // scene file or name, checkpoint, run directory; empty: the default scene
  int frames = 0;          // scripted mode: frames to render once a snapshot is shown, then exit
  std::string screenshot;  // scripted mode: PNG written after the last frame
  bool run = false;        // start running (a checkpoint otherwise opens paused)
  bool paused = false;     // a new sample stays paused after its preparation
  int hover_disk = -1;     // scripted mode: the pointer rests on this disk (tests the tooltip)
  std::string compare;     // KEY=VALUE: start in compare mode (compare.cpp); "compare_laws": the preset
  bool free_running = false;  // compare mode: the two engines not in lock step
  bool difference = false;    // compare mode: one canvas, B minus A
  int width = 1600, height = 960;
};

class App {
 public:
  // engine_b and lock: the second engine of the compare mode (compare.cpp), or none.
  App(EngineThread& engine, const AppOptions& options, EngineThread* engine_b = nullptr, PhaseLock* lock = nullptr);
  ~App();  // waits for screenshots still being encoded

  // Takes the newest frame from the engine (if any) and refreshes the plot data.
  void update_from_engine();
  // One UI frame: panels, and the scene drawn with `renderer` into the
  // framebuffer (fb_w x fb_h, `fb_scale` framebuffer pixels per window pixel).
  // Between ImGui::NewFrame and ImGui::Render; GL must be current.
  void frame(draw::Renderer& renderer, int fb_w, int fb_h, float fb_scale);
  // The path of a screenshot requested this frame ("" if none); the caller
  // reads the framebuffer after ImGui has drawn and hands it to save_screenshot.
  std::string take_screenshot_request();
  void save_screenshot(const std::string& path, int w, int h, std::vector<std::uint8_t> rgb_bottom_up, bool wait);
  // Scripted mode starts counting frames at this: a snapshot on screen (in
  // compare mode, both runs' from the shared sample).
  bool has_snapshot() const { return engine_.frame().has_snapshot && (compare_.stage == CompareStage::off || compare_running()); }
  // Where disk k's centre was drawn in the last frame (window pixels); false
  // before a frame showed it.
  bool pixel_of_disk(int k, float& px, float& py) const;
  // The disk whose tooltip the last frame showed, or -1; and what it said.
  int hovered_disk() const { return hovered_; }
  // Compare mode: where the two runs are ("" when off), and whether they are
  // within the lock's slack of each other in cycle phase (always, free-running).
  std::string compare_report(bool* in_step) const;
  const std::string& hover_text() const { return hover_text_; }

 private:
  void controls_panel(float x, float y, float w, float h);
  void plots_panel(float x, float y, float w, float h);
  void status_bar(float x, float y, float w, float h);
  void scene_view(draw::Renderer& renderer, float x, float y, float w, float h, int fb_w, int fb_h, float fb_scale);
  void send_scene();
  void canvas(draw::Renderer& renderer, const Snapshot& snap, const std::string& title, const draw::DrawParams& params,
              float x, float y, float w, float h, int fb_w, int fb_h, float fb_scale, bool hover);
  // Compare mode (compare.cpp).
  enum class CompareStage { off, preparing, saving, running };
  struct CompareParams {  // what the compare panel edits
    int key = 0;          // into compare_keys()
    std::string value = "objective";
    bool lock_step = true;
    bool difference = false;
    CompareStage stage = CompareStage::off;
    std::string assignment;  // of the comparison running
    std::string sample;      // the shared checkpoint
    std::uint64_t a_run = 0;  // engine A's run before the new sample
  };
  void compare_panel();
  void compare_update();
  void compare_send_scene();
  bool compare_running() const;
  void start_compare(const Scene& a, const std::string& assignment);
  void compare_views(draw::Renderer& renderer, float x, float y, float w, float h, int fb_w, int fb_h, float fb_scale);
  void compare_plots(float full, float avail);
  void load_input(const std::string& input);
  void note(const std::string& m);

  EngineThread& engine_;
  EngineThread* engine_b_ = nullptr;
  PhaseLock* lock_ = nullptr;
  CompareParams compare_;
  std::vector<SeriesSample> series_b_;
  std::uint64_t series_b_run_ = ~0ull;
  AppOptions options_;
  Scene edit_;                   // the parameters as being edited
  std::uint64_t edit_run_ = ~0ull;
  std::uint64_t series_run_ = ~0ull;
  std::vector<SeriesSample> series_;  // the UI's flat copy of the history, appended to
  draw::DrawParams params_;
  draw::ViewTransform view_;
  bool auto_fit_ = true;
  std::vector<std::string> presets_;
  int preset_ = 0;
  std::string checkpoint_path_ = "viewer-checkpoint.bin";
  std::string screenshot_request_;
  double speed_ = 10000.0;       // steps/s when not unlimited
  bool unlimited_ = true;
  std::string message_;
  std::uint64_t engine_message_seq_ = 0;
  double fps_ = 0.0;
  double fps_t0_ = 0.0;
  int fps_frames_ = 0;
  std::vector<std::future<std::string>> pending_png_;
  bool view_valid_ = false;
  int hovered_ = -1;
  std::string hover_text_;
};

// The number of ratchet contacts per cycle (docs/model.md §8.10), for the plots.
std::vector<draw::plot::Series> ratchet_series(const std::vector<CycleRecord>& c);
draw::plot::Axes ratchet_axes();

// What ratchet run checks before it runs, for the input given on the command
// line: the scene (keys, ranges, the sample, the time step's bound) or the
// checkpoint. Throws what ratchet run throws (headless/exit_codes.h maps it).
void check_input(const std::string& input);

}  // namespace ratchet::viewer

#include "app.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "ratchet/draw/overlay.h"
#include "ratchet/draw/plots.h"
#include "ratchet/draw/png.h"
#include "ratchet/assets.h"
#include "ratchet/run_dir.h"
#include "exit_codes.h"
#include "ratchet/scene_io.h"
#include "status.h"

namespace fs = std::filesystem;

namespace ratchet::viewer {

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Slider on a double; true when an edit was finished (released), which is
// when a live parameter is sent: dragging does not flood the engine.
bool slider(const char* label, double& v, double lo, double hi, const char* fmt, bool log = false) {
  ImGui::SliderScalar(label, ImGuiDataType_Double, &v, &lo, &hi, fmt,
                      log ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None);
  return ImGui::IsItemDeactivatedAfterEdit();
}

template <class E>
bool enum_combo(const char* label, E& value, std::initializer_list<E> options) {
  bool changed = false;
  if (ImGui::BeginCombo(label, to_string(value))) {
    for (E o : options)
      if (ImGui::Selectable(to_string(o), o == value)) {
        changed = o != value;
        value = o;
      }
    ImGui::EndCombo();
  }
  return changed;
}

}  // namespace

App::App(EngineThread& engine, const AppOptions& options, EngineThread* engine_b, PhaseLock* lock)
    : engine_(engine), engine_b_(engine_b), lock_(lock), options_(options) {
  params_.contacts = true;
  params_.color = draw::ColorField::coordination;
  std::error_code ec;
  try {
    for (const auto& e : fs::directory_iterator(fs::path(assets_dir()) / "scenes", ec))
      if (e.path().extension() == ".json") presets_.push_back(e.path().string());
  } catch (const std::invalid_argument& e) {  // no presets; a scene can still be given
    note(e.what());
  }
  std::sort(presets_.begin(), presets_.end());
  if (options_.paused) engine_.send({Command::pause, {}, {}, 0.0});
  compare_.lock_step = !options_.free_running;
  compare_.difference = options_.difference;
  if (!options_.compare.empty() && engine_b_) {
    try {
      const bool preset = options_.compare == "compare_laws";
      Scene a = preset ? load_scene(find_scene("ratcheting"))
                       : options_.input.empty() ? DefaultScene() : load_scene(find_scene(options_.input));
      edit_ = a;
      start_compare(a, preset ? "contact.tangential=objective" : options_.compare);
    } catch (const std::exception& e) {
      note(e.what());
    }
  } else {
    load_input(options_.input);
  }
  if (options_.run) engine_.send({Command::run, {}, {}, 0.0});
  fps_t0_ = now_s();
}

App::~App() {
  for (auto& f : pending_png_) f.wait();
}

void App::note(const std::string& m) { message_ = m; }

void check_input(const std::string& input) {
  const run_dir::Input in = run_dir::resolve_input(input);
  if (in.kind == run_dir::Input::Kind::scene) {
    const Simulation sim(load_scene(in.path));
  } else {
    load_checkpoint_input(in.path);
  }
}

void App::load_input(const std::string& input) {
  try {
    if (input.empty()) {
      edit_ = DefaultScene();
      engine_.send({Command::new_sample, edit_, {}, 0.0});
      return;
    }
    const run_dir::Input in = run_dir::resolve_input(input);
    const std::string& path = in.path;
    if (in.kind == run_dir::Input::Kind::scene) {
      edit_ = load_scene(path);
      // A scene that records the vortex field or the contact picture is
      // there to show it (the vortex_cells preset).
      if (edit_.output.fields) params_.vortex = true;
      engine_.send({Command::new_sample, edit_, {}, 0.0});
    } else {
      engine_.send({Command::load_checkpoint, {}, path, 0.0});
      checkpoint_path_ = path;
    }
  } catch (const std::exception& e) {
    note(e.what());
  }
}

void App::update_from_engine() {
  compare_update();
  if (!engine_.poll()) return;
  const Frame& f = engine_.frame();
  if (f.run != edit_run_ && f.has_snapshot) {  // a new run: the panels show its parameters
    edit_ = f.scene;
    edit_run_ = f.run;
    auto_fit_ = true;
  }
  if (f.run != series_run_) {
    series_.clear();
    series_run_ = f.run;
  }
  // Append what is new: the history only grows within a run.
  const std::size_t n = f.history.size();
  series_.reserve(n);
  for (std::size_t k = series_.size(); k < n; ++k) series_.push_back(f.history.at(k));
  if (f.message_seq != engine_message_seq_) {
    engine_message_seq_ = f.message_seq;
    message_ = f.message;
  }
}

void App::send_scene() {
  engine_.send({Command::set_scene, edit_, {}, 0.0});
  compare_send_scene();  // B gets the same change, its key kept
}

std::string App::take_screenshot_request() {
  std::string s;
  s.swap(screenshot_request_);
  return s;
}

void App::save_screenshot(const std::string& path, int w, int h, std::vector<std::uint8_t> rgb, bool wait) {
  // Encoding a busy 1024^2 frame takes 0.15-0.35 s (docs/building.md §11): off the UI thread.
  auto job = [path, w, h, px = std::move(rgb)]() -> std::string {
    try {
      draw::write_png(path, w, h, draw::flip_rows(px, w, h, 3));
      return "screenshot " + path;
    } catch (const std::exception& e) {
      return e.what();
    }
  };
  if (wait) {
    note(job());
    return;
  }
  pending_png_.push_back(std::async(std::launch::async, std::move(job)));
}

void App::frame(draw::Renderer& renderer, int fb_w, int fb_h, float fb_scale) {
  // Finished screenshots report back.
  for (auto it = pending_png_.begin(); it != pending_png_.end();)
    if (it->wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
      note(it->get());
      it = pending_png_.erase(it);
    } else {
      ++it;
    }
  ++fps_frames_;
  const double t = now_s();
  if (t - fps_t0_ >= 0.5) {
    fps_ = fps_frames_ / (t - fps_t0_);
    fps_frames_ = 0;
    fps_t0_ = t;
  }
  const ImVec2 ds = ImGui::GetIO().DisplaySize;
  const float left = std::min(340.0f, 0.3f * ds.x), right = std::min(440.0f, 0.32f * ds.x), status = 26.0f;
  controls_panel(0, 0, left, ds.y - status);
  plots_panel(ds.x - right, 0, right, ds.y - status);
  status_bar(0, ds.y - status, ds.x, status);
  scene_view(renderer, left, 0, ds.x - left - right, ds.y - status, fb_w, fb_h, fb_scale);
}

void App::controls_panel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Controls", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const Frame& f = engine_.frame();
  ImGui::PushItemWidth(-130);

  // Run control.
  const bool running = f.state == EngineState::running || (f.state == EngineState::preparing);
  if (ImGui::Button(running ? "Pause" : "Run", ImVec2(70, 0)))
    engine_.send({running ? Command::pause : Command::run, {}, {}, 0.0});
  ImGui::SameLine();
  if (ImGui::Button("Step")) engine_.send({Command::step, {}, {}, 0.0});
  ImGui::SameLine();
  if (ImGui::Button("One cycle")) engine_.send({Command::cycle, {}, {}, 0.0});
  ImGui::SameLine();
  if (ImGui::Button("Reset")) engine_.send({Command::new_sample, edit_, {}, 0.0});
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("a new sample with the parameters below");
  if (ImGui::Checkbox("unlimited", &unlimited_)) engine_.send({Command::set_speed, {}, {}, unlimited_ ? 0.0 : speed_});
  ImGui::SameLine();
  ImGui::BeginDisabled(unlimited_);
  ImGui::SetNextItemWidth(-1);
  if (slider("##speed", speed_, 10.0, 1e6, "%.0f steps/s", true))
    engine_.send({Command::set_speed, {}, {}, speed_});
  ImGui::EndDisabled();

  if (ImGui::CollapsingHeader("Loading and contacts (live)", ImGuiTreeNodeFlags_DefaultOpen)) {
    bool send = false;
    send |= slider("P0 / k_n", edit_.loading.p0, 1e-5, 1e-2, "%.2e", true);
    send |= slider("delta sigma / P0", edit_.loading.delta_sigma, 0.0, 0.95, "%.3f");
    send |= slider("t0 / t_s", edit_.loading.t0, 100.0, 1e5, "%.0f", true);
    send |= slider("mu", edit_.contact.mu, 0.0, 1.0, "%.3f");
    send |= slider("k_t / k_n", edit_.contact.kt_over_kn, 0.0, 1.0, "%.3f");
    send |= slider("1/gamma_n / t_s", edit_.contact.inv_gamma_n, 1.0, 1e4, "%.0f", true);
    send |= slider("1/gamma_t / t_s", edit_.contact.inv_gamma_t, 1.0, 1e4, "%.0f", true);
    send |= slider("dt / bound", edit_.integration.dt_fraction, 0.05, 1.0, "%.2f");
    send |= enum_combo("integrator", edit_.integration.integrator, {Integrator::gear5, Integrator::verlet});
    send |= enum_combo("tangential", edit_.contact.tangential, {TangentialLaw::classic, TangentialLaw::objective});
    if (send) send_scene();
  }
  if (ImGui::CollapsingHeader("New sample", ImGuiTreeNodeFlags_DefaultOpen)) {
    ImGui::InputInt("disks N", &edit_.particles.count, 50, 500);
    edit_.particles.count = std::clamp(edit_.particles.count, 2, 200000);
    int seed = static_cast<int>(edit_.particles.seed);
    if (ImGui::InputInt("seed", &seed)) edit_.particles.seed = static_cast<std::uint64_t>(std::max(seed, 0));
    slider("polydispersity", edit_.particles.radius_sd, 0.0, 0.5, "%.3f");
    if (ImGui::Button("Build new sample")) engine_.send({Command::new_sample, edit_, {}, 0.0});
  }
  if (ImGui::CollapsingHeader("Presets") && !presets_.empty()) {
    preset_ = std::clamp(preset_, 0, static_cast<int>(presets_.size()) - 1);
    if (ImGui::BeginCombo("scene", fs::path(presets_[preset_]).stem().string().c_str())) {
      for (int k = 0; k < static_cast<int>(presets_.size()); ++k)
        if (ImGui::Selectable(fs::path(presets_[k]).stem().string().c_str(), k == preset_)) preset_ = k;
      ImGui::EndCombo();
    }
    if (ImGui::Button("Load preset")) load_input(presets_[preset_]);
  }
  compare_panel();
  if (ImGui::CollapsingHeader("Checkpoint")) {
    ImGui::InputText("file", &checkpoint_path_);
    if (ImGui::Button("Save")) engine_.send({Command::save_checkpoint, {}, checkpoint_path_, 0.0});
    ImGui::SameLine();
    if (ImGui::Button("Load")) engine_.send({Command::load_checkpoint, {}, checkpoint_path_, 0.0});
  }
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) {
    enum_combo("colour", params_.color,
               {draw::ColorField::uniform, draw::ColorField::radius, draw::ColorField::rotation,
                draw::ColorField::coordination, draw::ColorField::displacement, draw::ColorField::vorticity});
    ImGui::Checkbox("disks", &params_.disks);
    ImGui::SameLine();
    ImGui::Checkbox("contacts", &params_.contacts);
    ImGui::SameLine();
    ImGui::Checkbox("vortex", &params_.vortex);
    ImGui::SameLine();
    ImGui::Checkbox("walls", &params_.walls);
    if (params_.vortex) {
      ImGui::Checkbox("vorticity shading", &params_.vorticity_shading);
      ImGui::SameLine();
      ImGui::Checkbox("vortex cells", &params_.vortex_cells);
    }
    ImGui::Checkbox("ratchet contacts", &params_.ratchet);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("contacts sliding the same way cycle after cycle: slip per cycle as arrows, colour: age "
                        "(docs/model.md 8.10)");
    ImGui::SameLine();
    ImGui::Checkbox("contact picture", &params_.embedded);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("at each contact, the two embedded points' displacements over the last cycle");
    // The vortex and contact views need per-cycle records the engine keeps
    // only on request (they cost time): ask for them, from the next cycle on.
    const bool want_fields = params_.vortex || params_.color == draw::ColorField::displacement ||
                             params_.color == draw::ColorField::vorticity;
    if (f.has_snapshot && ((want_fields && !edit_.output.fields) ||
                           (params_.embedded && !edit_.output.contact_displacements))) {
      edit_.output.fields |= want_fields;
      edit_.output.contact_displacements |= params_.embedded;
      send_scene();
    }
    if ((want_fields && f.snapshot.dx.empty()) || (params_.embedded && f.snapshot.embedded.empty()))
      ImGui::TextDisabled("recorded from the next full cycle on");
    ImGui::SliderFloat("max line px", &params_.force_width_max_px, 1.0f, 16.0f, "%.1f");
    const double mag_lo = 0.0, mag_hi = 1e5;
    ImGui::SliderScalar("arrow x (0 auto)", ImGuiDataType_Double, &params_.vortex_magnification, &mag_lo, &mag_hi,
                        "%.0f");
    if (ImGui::Button("Fit to box")) auto_fit_ = true;
    ImGui::SameLine();
    if (ImGui::Button("Screenshot")) {
      char name[64];
      const std::time_t now = std::time(nullptr);
      std::strftime(name, sizeof name, "ratchet-%Y%m%d-%H%M%S.png", std::localtime(&now));
      screenshot_request_ = name;
    }
  }
  ImGui::PopItemWidth();
  ImGui::End();
}

void App::plots_panel(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("Plots", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  const Frame& f = engine_.frame();
  static const std::vector<CycleRecord> kNone;
  const std::vector<CycleRecord>& cycles = f.history.cycles ? *f.history.cycles : kNone;
  namespace pl = draw::plot;
  const float avail = ImGui::GetContentRegionAvail().y - 3 * ImGui::GetStyle().ItemSpacing.y;
  const float full = ImGui::GetContentRegionAvail().x;
  if (compare_running()) {
    compare_plots(full, avail);
    ImGui::End();
    return;
  }
  pl::plot_widget("##loop", ImVec2(full, std::floor(avail * 0.31f)), pl::loop_axes(),
                  pl::loop_series(series_, cycles, f.period));
  pl::plot_widget("##gamma_p", ImVec2(full, std::floor(avail * 0.19f)), pl::gamma_p_axes(), pl::gamma_p_series(cycles));
  pl::plot_widget("##sliding", ImVec2(full, std::floor(avail * 0.16f)), pl::sliding_axes(f.period),
                  pl::sliding_series(series_, f.period));
  pl::plot_widget("##energy", ImVec2(full, std::floor(avail * 0.17f)), pl::energy_axes(), pl::energy_series(cycles));
  // The bottom row in thirds: M_R, zeta, and the ratchet contacts per cycle.
  const float third = std::floor((full - 2 * ImGui::GetStyle().ItemSpacing.x) / 3);
  pl::plot_widget("##m_r", ImVec2(third, std::floor(avail * 0.17f)), pl::m_r_axes(), pl::m_r_series(cycles));
  ImGui::SameLine();
  pl::plot_widget("##zeta", ImVec2(third, std::floor(avail * 0.17f)), pl::zeta_axes(), pl::zeta_series(cycles));
  ImGui::SameLine();
  pl::plot_widget("##ratchet", ImVec2(third, std::floor(avail * 0.17f)), ratchet_axes(), ratchet_series(cycles));
  ImGui::End();
}

void App::status_bar(float x, float y, float w, float h) {
  ImGui::SetNextWindowPos(ImVec2(x, y));
  ImGui::SetNextWindowSize(ImVec2(w, h));
  ImGui::Begin("##status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings);
  const Frame& f = engine_.frame();
  if (f.state == EngineState::preparing)
    ImGui::Text("%s  %.0f t_s", to_string(f.state), f.prep_time_ts);
  else
    ImGui::Text("%s  t = %.5g s  cycle %d  step %lld/%lld", to_string(f.state), f.snapshot.time, f.snapshot.cycle,
                f.step_in_cycle, f.steps_per_cycle);
  ImGui::SameLine();
  ImGui::Text("|  %.3g steps/s  |  %.0f fps  |  %zu disks  |  dt %.2f of bound", f.steps_per_s, fps_,
              f.snapshot.x.size(), f.dt_bound > 0 ? f.dt / f.dt_bound : 0.0);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("dt = %.3g s, stability bound %.3g s", f.dt, f.dt_bound);
  if (f.has_snapshot) {
    ImGui::SameLine();
    ImGui::Text("|  phi %.4f  z %.2f (%.2f w/o rattlers)", f.packing.phi, f.packing.z, f.packing.z_nr);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("solid fraction; contacts per disk, and among the non-rattlers (%d rattlers, %.1f %%; "
                        "isostatic: 3 with friction, 4 without); mean overlap %.3g mean radii",
                        f.packing.rattlers, 100.0 * f.packing.rattler_fraction, f.packing.overlap_mean);
  }
  if (f.snapshot.cycle > 0) {
    ImGui::SameLine();
    ImGui::Text("|  %s", f.regime.name.c_str());
    if (ImGui::IsItemHovered() && !f.regime.reason.empty()) ImGui::SetTooltip("%s", f.regime.reason.c_str());
  }
  const std::vector<std::string> warn =
      run_warnings(series_, StatusInputs{f.dt, f.dt_bound, f.snapshot.p0, std::max(f.series_per_cycle, 2)});
  for (const auto& m : warn) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.8f, 0.45f, 0.0f, 1), "|  %s", m.c_str());
  }
  if (!message_.empty()) {
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(0.75f, 0.2f, 0.1f, 1), "|  %s", message_.c_str());
  }
  ImGui::End();
}

bool App::pixel_of_disk(int k, float& px, float& py) const {
  const Snapshot& s = engine_.frame().snapshot;
  if (!view_valid_ || k < 0 || k >= static_cast<int>(s.x.size())) return false;
  const draw::Vec2d p = view_.to_pixel(s.x[k], s.y[k]);
  px = static_cast<float>(p.x);
  py = static_cast<float>(p.y);
  return true;
}

void App::scene_view(draw::Renderer& renderer, float x, float y, float w, float h, int fb_w, int fb_h, float s) {
  const Frame& f = engine_.frame();
  hovered_ = -1;
  if (!f.has_snapshot || f.snapshot.x.empty()) {
    ImGui::GetBackgroundDrawList()->AddText(ImVec2(x + 20, y + 20), IM_COL32(60, 60, 60, 255),
                                            f.state == EngineState::preparing ? "preparing the sample ..." : "no sample");
    return;
  }
  if (compare_running()) {
    compare_views(renderer, x, y, w, h, fb_w, fb_h, s);
    return;
  }
  canvas(renderer, f.snapshot, f.scene.name, params_, x, y, w, h, fb_w, fb_h, s, true);
}

// One canvas: `snap` drawn with `params` through view_ shifted to the
// rectangle (x, y, w, h). interactive: the mouse pans and zooms view_ here
// (every canvas of the compare mode is, so that they move together).
void App::canvas(draw::Renderer& renderer, const Snapshot& snap, const std::string& title,
                 const draw::DrawParams& params, float x, float y, float w, float h, int fb_w, int fb_h, float s,
                 bool hover) {
  ImGuiIO& io = ImGui::GetIO();
  const std::string caption = draw::wrap_fields(title + "   " + draw::snapshot_caption(snap), w - 20);
  const float lab = params.walls && params.wall_labels ? draw::wall_label_height() : 0.0f;
  const float cap = ImGui::CalcTextSize(caption.c_str()).y + 12 + lab, leg = draw::color_legend_height() + 10 + lab;
  // Fit: the box in the area between the caption and the legend strip.
  if (auto_fit_) view_ = draw::ViewTransform::fit(snap.box_w, snap.box_h, x, y + cap, w, h - cap - leg, 12.0);
  view_.vx = x, view_.vy = y, view_.vw = std::floor(w), view_.vh = std::floor(h);
  view_valid_ = true;
  if (auto_fit_) {  // centre of the fitted area, whatever the viewport
    view_.cx = 0.5 * snap.box_w;
    view_.cy = 0.5 * snap.box_h - 0.5 * (leg - cap) / view_.scale;
  }
  // Mouse: drag to pan, wheel to zoom about the pointer, double-click to fit.
  const ImVec2 m = io.MousePos;
  if (!io.WantCaptureMouse && view_.contains_pixel(m.x, m.y)) {
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f) && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
      view_.pan_pixels(io.MouseDelta.x, io.MouseDelta.y);
      auto_fit_ = false;
    }
    if (io.MouseWheel != 0) {
      view_.zoom_at(m.x, m.y, std::pow(1.15, io.MouseWheel));
      auto_fit_ = false;
    }
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) auto_fit_ = true;
    // Hovering a disk: what it is and what touches it.
    if (hover && !ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f)) {
      const draw::Vec2d wpt = view_.to_world(m.x, m.y);
      const int k = draw::pick_disk(snap, wpt.x, wpt.y);
      if (k >= 0) {
        hover_text_ = draw::disk_tooltip(snap, k);
        ImGui::SetTooltip("%s", hover_text_.c_str());
        hovered_ = k;
      }
    }
  }
  // The same transform in framebuffer pixels (HiDPI: fb_scale per window pixel).
  draw::ViewTransform fbv = view_;
  fbv.vx *= s, fbv.vy *= s, fbv.vw = std::floor(fbv.vw * s), fbv.vh = std::floor(fbv.vh * s), fbv.scale *= s;
  draw::DrawParams p = params;
  p.clear = false;
  const draw::DrawResult r = renderer.draw(snap, p, fbv, fb_w, fb_h);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  if (p.walls && p.wall_labels) draw::draw_wall_labels(dl, snap, view_);
  draw::draw_text_box(dl, ImVec2(x + 6, y + 4), caption);
  float lx = x + 6;
  const float ly = y + h - leg + 4;
  if (p.disks && p.color != draw::ColorField::uniform) {
    draw::draw_color_legend(dl, ImVec2(lx, ly), 260, r.scale);
    lx += 270;
  }
  if (p.contacts || p.vortex || p.ratchet) draw::draw_line_legend(dl, ImVec2(lx, ly), p, r);
}

}  // namespace ratchet::viewer

// The viewer's compare mode: one prepared sample run twice, A as the scene
// is and B with one key changed (headless/compare_scene.h, the same check as
// `ratchet run --compare`), each in its own engine thread, in lock step by
// cycle phase (phase_lock.h) or free-running; two canvases that pan and zoom
// together, or one of the difference (B minus A since the start); the plots
// of both overlaid, with the difference of gamma_P.
//
// The shared sample: engine A prepares the scene and stops at the start of
// loading; its checkpoint there is loaded by engine B, which then applies
// B's key as a live change (Simulation::update_scene). Both then start
// from the same state, bit for bit.
#include <imgui.h>
#include <imgui_stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app.h"
#include "compare_scene.h"
#include "ratchet/draw/overlay.h"
#include "ratchet/draw/plots.h"
#include "ratchet/scene_io.h"

namespace fs = std::filesystem;

namespace ratchet::viewer {

namespace {

// The keys offered, with a first value to try.
struct CompareKey {
  const char* key;
  const char* value;
};
const CompareKey kKeys[] = {{"contact.tangential", "objective"},      {"contact.mu", "0.2"},
                            {"loading.delta_sigma", "0.3"},          {"integration.dt_fraction", "0.25"},
                            {"integration.integrator", "verlet"},    {"contact.kt_over_kn", "0.5"}};

const ImU32 kColorA = IM_COL32(30, 90, 180, 255), kColorB = IM_COL32(210, 90, 20, 255),
            kColorDiff = IM_COL32(40, 140, 60, 255);

std::vector<draw::plot::Series> recolor(std::vector<draw::plot::Series> v, ImU32 c, const std::string& tag) {
  for (auto& s : v) {
    s.color = c;
    s.name = tag + " " + s.name;
  }
  return v;
}

}  // namespace

std::vector<draw::plot::Series> ratchet_series(const std::vector<CycleRecord>& c) {
  draw::plot::Series s;
  s.name = "ratchet contacts";
  s.markers = c.size() <= 60;
  s.monotonic_x = true;
  for (const auto& r : c) s.x.push_back(r.cycle), s.y.push_back(r.ratchet_contacts);
  return c.empty() ? std::vector<draw::plot::Series>{} : std::vector<draw::plot::Series>{s};
}

draw::plot::Axes ratchet_axes() {
  draw::plot::Axes a = draw::plot::gamma_p_axes();
  a.title = "ratchet contacts";
  a.ylabel = "count";
  return a;
}

bool App::compare_running() const { return compare_.stage == CompareStage::running && engine_b_; }

void App::start_compare(const Scene& a, const std::string& assignment) {
  if (!engine_b_) return;
  try {
    compare_scene(a, assignment);  // refused keys and values, before anything runs
  } catch (const std::exception& e) {
    note(e.what());
    return;
  }
  const fs::path dir = fs::temp_directory_path() / ("ratchet-viewer-" + std::to_string(getpid()));
  std::error_code ec;
  fs::create_directories(dir, ec);
  compare_.sample = (dir / "sample.ckpt").string();
  fs::remove(compare_.sample, ec);
  compare_.assignment = assignment;
  compare_.a_run = engine_.frame().run;
  compare_.stage = CompareStage::preparing;
  if (lock_) lock_->on = false;
  engine_b_->send({Command::pause, {}, {}, 0.0});
  // A stops at the start of loading: its state there is the shared sample.
  engine_.send({Command::pause, {}, {}, 0.0});
  engine_.send({Command::new_sample, a, {}, 0.0});
  note("compare: preparing the sample, then A and B (" + assignment + ")");
}

void App::compare_update() {
  if (!engine_b_ || compare_.stage == CompareStage::off) return;
  const Frame& fa = engine_.frame();
  if (compare_.stage == CompareStage::preparing) {
    if (fa.run != compare_.a_run && fa.has_snapshot && fa.state == EngineState::paused && fa.snapshot.cycle == 0 &&
        fa.step_in_cycle == 0) {
      engine_.send({Command::save_checkpoint, {}, compare_.sample, 0.0});
      compare_.stage = CompareStage::saving;
    } else if (fa.state == EngineState::failed) {
      compare_.stage = CompareStage::off;
    }
  } else if (compare_.stage == CompareStage::saving) {
    std::error_code ec;
    if (fs::exists(compare_.sample, ec)) {  // written atomically: complete when it exists
      Scene b = fa.scene;
      try {
        b = compare_scene(fa.scene, compare_.assignment);
      } catch (const std::exception& e) {
        note(e.what());
        compare_.stage = CompareStage::off;
        return;
      }
      engine_b_->send({Command::load_checkpoint, {}, compare_.sample, 0.0});
      engine_b_->send({Command::set_scene, b, {}, 0.0});
      if (lock_) lock_->on = compare_.lock_step;
      engine_.send({Command::run, {}, {}, 0.0});
      engine_b_->send({Command::run, {}, {}, 0.0});
      compare_.stage = CompareStage::running;
    }
  }
  if (engine_b_->poll()) {
    const Frame& fb = engine_b_->frame();
    if (fb.run != series_b_run_) {
      series_b_.clear();
      series_b_run_ = fb.run;
    }
    for (std::size_t k = series_b_.size(); k < fb.history.size(); ++k) series_b_.push_back(fb.history.at(k));
  }
}

std::string App::compare_report(bool* in_step) const {
  if (!compare_running()) return "";
  const Frame &fa = engine_.frame(), &fb = engine_b_->frame();
  auto phase = [](const Frame& f) {
    return f.snapshot.cycle + (f.steps_per_cycle > 0 ? static_cast<double>(f.step_in_cycle) / static_cast<double>(f.steps_per_cycle) : 0.0);
  };
  const double a = phase(fa), b = phase(fb), apart = std::fabs(a - b);
  // The frames are published up to 16 ms apart: a frame's worth of steps on top of the slack.
  const double step = fa.steps_per_cycle > 0 ? 1.0 / static_cast<double>(fa.steps_per_cycle) : 0.0;
  const double frame_steps = std::max(fa.steps_per_s, fb.steps_per_s) * 0.05 * step;
  *in_step = !compare_.lock_step || apart <= lock_->slack + frame_steps + 2 * step;
  char b_law[64];
  std::snprintf(b_law, sizeof b_law, "%s/%s", to_string(fa.scene.contact.tangential), to_string(fb.scene.contact.tangential));
  char out[400];
  std::snprintf(out, sizeof out,
                "compare: B %s, tangential law A/B %s, %zu/%zu disks, A phase %.5f, B phase %.5f cycles, apart %.2e "
                "cycles, %s",
                compare_.assignment.c_str(), b_law, fa.snapshot.x.size(), fb.snapshot.x.size(), a, b, apart,
                !compare_.lock_step ? "free-running" : *in_step ? "in lock step" : "NOT in lock step");
  return out;
}

// A live change made in the panels applies to both runs: B gets the edited
// parameters with its key set again (a change of that key itself then
// applies to A only, which is what makes the two differ).
void App::compare_send_scene() {
  if (!compare_running()) return;
  try {
    engine_b_->send({Command::set_scene, compare_scene(edit_, compare_.assignment), {}, 0.0});
  } catch (const std::exception& e) {  // A now has B's value: the two runs are the same law
    note(std::string("B not changed: ") + e.what());
  }
}

void App::compare_panel() {
  if (!engine_b_ || !ImGui::CollapsingHeader("Compare (two runs of one sample)", compare_.stage != CompareStage::off
                                                                                     ? ImGuiTreeNodeFlags_DefaultOpen
                                                                                     : 0))
    return;
  const int nkeys = static_cast<int>(sizeof kKeys / sizeof kKeys[0]);
  compare_.key = std::clamp(compare_.key, 0, nkeys - 1);
  if (ImGui::BeginCombo("B's key", kKeys[compare_.key].key)) {
    for (int k = 0; k < nkeys; ++k)
      if (ImGui::Selectable(kKeys[k].key, k == compare_.key)) {
        compare_.key = k;
        compare_.value = kKeys[k].value;
      }
    ImGui::EndCombo();
  }
  ImGui::InputText("B's value", &compare_.value);
  if (ImGui::Button("Compare")) start_compare(edit_, std::string(kKeys[compare_.key].key) + "=" + compare_.value);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("prepare the parameters above once, run A with them and B with the key");
  ImGui::SameLine();
  if (ImGui::Button("compare_laws")) {
    try {
      edit_ = load_scene(find_scene("ratcheting"));
      start_compare(edit_, "contact.tangential=objective");
    } catch (const std::exception& e) {
      note(e.what());
    }
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("the default scene under the classic (A) and the objective (B) law");
  ImGui::SameLine();
  if (ImGui::Button("Stop")) {
    compare_.stage = CompareStage::off;
    if (lock_) lock_->on = false;
    engine_b_->send({Command::pause, {}, {}, 0.0});
  }
  if (ImGui::Checkbox("lock step (cycle phase)", &compare_.lock_step) && lock_)
    lock_->on = compare_.lock_step && compare_running();
  ImGui::SameLine();
  ImGui::Checkbox("B - A", &compare_.difference);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("one canvas: the displacement of B minus A since the start");
  if (compare_running()) {
    const Frame &fa = engine_.frame(), &fb = engine_b_->frame();
    ImGui::Text("B: %s   (A cycle %d, B cycle %d)", compare_.assignment.c_str(), fa.snapshot.cycle, fb.snapshot.cycle);
  } else if (compare_.stage != CompareStage::off) {
    ImGui::TextDisabled("preparing the shared sample ...");
  }
}

void App::compare_views(draw::Renderer& renderer, float x, float y, float w, float h, int fb_w, int fb_h, float s) {
  const Frame &fa = engine_.frame(), &fb = engine_b_->frame();
  if (!fb.has_snapshot || fb.snapshot.x.size() != fa.snapshot.x.size()) {
    canvas(renderer, fa.snapshot, "A: " + fa.scene.name, params_, x, y, w, h, fb_w, fb_h, s, true);
    return;
  }
  if (compare_.difference) {
    // Both started from the same positions: B - A now is the difference of
    // their displacements since the start; its non-affine part as the
    // vortex view draws a cycle's field.
    Snapshot d = fa.snapshot;
    d.dx.resize(d.x.size());
    d.dy.resize(d.x.size());
    for (std::size_t k = 0; k < d.x.size(); ++k) {
      d.dx[k] = fb.snapshot.x[k] - fa.snapshot.x[k];
      d.dy[k] = fb.snapshot.y[k] - fa.snapshot.y[k];
    }
    if (fb.snapshot.rattler.size() == d.rattler.size())
      for (std::size_t k = 0; k < d.rattler.size(); ++k) d.rattler[k] |= fb.snapshot.rattler[k];
    d.vortex.reset();
    draw::DrawParams p = params_;
    p.vortex = true;
    p.contacts = p.embedded = p.ratchet = false;
    p.color = draw::ColorField::uniform;
    canvas(renderer, d, "B - A since the start (B: " + compare_.assignment + ")", p, x, y, w, h, fb_w, fb_h, s, false);
    return;
  }
  const float half = std::floor(0.5f * w);
  // B first: view_ ends with A's viewport (picking and the hover test use it).
  canvas(renderer, fb.snapshot, "B: " + compare_.assignment, params_, x + half, y, w - half, h, fb_w, fb_h, s, false);
  canvas(renderer, fa.snapshot, "A: " + fa.scene.name, params_, x, y, half, h, fb_w, fb_h, s, true);
  ImGui::GetBackgroundDrawList()->AddLine(ImVec2(x + half + 0.5f, y), ImVec2(x + half + 0.5f, y + h),
                                          IM_COL32(150, 150, 150, 255));
}

void App::compare_plots(float full, float avail) {
  namespace pl = draw::plot;
  const Frame &fa = engine_.frame(), &fb = engine_b_->frame();
  static const std::vector<CycleRecord> kNone;
  const std::vector<CycleRecord>& ca = fa.history.cycles ? *fa.history.cycles : kNone;
  const std::vector<CycleRecord>& cb = fb.history.cycles ? *fb.history.cycles : kNone;
  auto both = [&](std::vector<pl::Series> a, std::vector<pl::Series> b) {
    auto v = recolor(std::move(a), kColorA, "A");
    auto w = recolor(std::move(b), kColorB, "B");
    v.insert(v.end(), w.begin(), w.end());
    return v;
  };
  auto legend = [](pl::Axes a) {
    a.legend = true;
    return a;
  };
  // The loops: the last cycle of each (older cycles fade as in one run).
  pl::LoopStyle la, lb;
  la.current = kColorA, la.older = IM_COL32(120, 160, 220, 255);
  lb.current = kColorB, lb.older = IM_COL32(240, 170, 120, 255);
  auto loops = pl::loop_series(series_, ca, fa.period, la);
  const auto loops_b = pl::loop_series(series_b_, cb, fb.period, lb);
  loops.insert(loops.end(), loops_b.begin(), loops_b.end());
  pl::Axes loop_axes = pl::loop_axes();
  loop_axes.title += "  (A blue, B orange)";
  pl::plot_widget("##loop_ab", ImVec2(full, std::floor(avail * 0.27f)), loop_axes, loops);
  // gamma_P of both, and B - A per cycle.
  auto gp = both(pl::gamma_p_series(ca), pl::gamma_p_series(cb));
  pl::Series diff;
  diff.color = kColorDiff;
  diff.name = "B - A";
  diff.markers = true;
  for (std::size_t k = 0; k < std::min(ca.size(), cb.size()); ++k) {
    diff.x.push_back(ca[k].cycle);
    diff.y.push_back(cb[k].gamma_p - ca[k].gamma_p);
  }
  pl::plot_widget("##gamma_p_ab", ImVec2(full, std::floor(avail * 0.19f)), legend(pl::gamma_p_axes()), gp);
  pl::Axes da = pl::gamma_p_axes();
  da.title = "difference of the permanent strain";
  da.ylabel = "gamma_P(B) - gamma_P(A)";
  pl::plot_widget("##d_gamma_p", ImVec2(full, std::floor(avail * 0.16f)), da,
                  diff.x.empty() ? std::vector<pl::Series>{} : std::vector<pl::Series>{diff});
  auto energy = [](const std::vector<CycleRecord>& c) {  // dissipation per cycle
    pl::Series s;
    s.name = "friction + viscous";
    s.markers = true;
    for (const auto& r : c) s.x.push_back(r.cycle), s.y.push_back(r.friction + r.viscous);
    return c.empty() ? std::vector<pl::Series>{} : std::vector<pl::Series>{s};
  };
  pl::Axes ea = pl::energy_axes();
  ea.title = "dissipation per cycle";
  ea.legend = true;
  pl::plot_widget("##energy_ab", ImVec2(full, std::floor(avail * 0.16f)), ea, both(energy(ca), energy(cb)));
  const float third = std::floor((full - 2 * ImGui::GetStyle().ItemSpacing.x) / 3), h = std::floor(avail * 0.18f);
  pl::plot_widget("##m_r_ab", ImVec2(third, h), pl::m_r_axes(), both(pl::m_r_series(ca), pl::m_r_series(cb)));
  ImGui::SameLine();
  pl::plot_widget("##zeta_ab", ImVec2(third, h), pl::zeta_axes(), both(pl::zeta_series(ca), pl::zeta_series(cb)));
  ImGui::SameLine();
  pl::plot_widget("##ratchet_ab", ImVec2(third, h), ratchet_axes(), both(ratchet_series(ca), ratchet_series(cb)));
}

}  // namespace ratchet::viewer

// The preparation of docs/model.md §7.2 and §7.5: compression to rest at P0 (at
// prep.mu, then at contact.mu), a target solid fraction by bisection over
// prep.mu, or a prepared checkpoint adopted whole.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "simulation_impl.h"
#include "time_scales.h"

namespace ratchet {

// prep.start = as_prepared: the checkpoint's whole state replaces the one
// built from its positions (which gave the scales and the wall masses above,
// the same as the checkpoint's when its scene agrees). What must agree for
// the state to be at rest under this scene is checked; the contact law's
// other parameters may differ (a lower mu truncates the springs at the first
// step, docs/model.md#preparation).
void Simulation::adopt_prepared() {
  const std::string& path = scene_.particles.packing;
  if (!is_checkpoint(path))
    throw std::invalid_argument("prep.start = \"as_prepared\": particles.packing '" + path +
                                "' is not a checkpoint; write one with `ratchet prepare SCENE --out FILE.ckpt`, or "
                                "set prep.start = \"compress\" to compress from its positions");
  Simulation src = load_checkpoint(path);
  const Scene& o = src.scene();
  auto refuse = [&](const std::string& why) {
    throw std::invalid_argument("prep.start = \"as_prepared\": '" + path + "' " + why);
  };
  if (!src.prepared() || src.step_in_cycle() != 0)
    refuse("is not a prepared sample at rest (it was written during the preparation or mid-cycle); write one with "
           "`ratchet prepare SCENE --out FILE.ckpt`");
  if (o.contact.k_n != scene_.contact.k_n || o.loading.p0 != scene_.loading.p0) {
    char msg[300];
    std::snprintf(msg, sizeof msg,
                  "was prepared at k_n = %g N/m, P0 = %g k_n; this scene has k_n = %g N/m, P0 = %g k_n: prepare a "
                  "sample at this scene's k_n and P0",
                  o.contact.k_n, o.loading.p0, scene_.contact.k_n, scene_.loading.p0);
    refuse(msg);
  }
  if (o.particles.density != scene_.particles.density)
    refuse("has another particles.density: set it to " + std::to_string(o.particles.density));
  if (o.integration.disk_order != scene_.integration.disk_order)
    refuse(std::string("keeps its disks in integration.disk_order = ") + to_string(o.integration.disk_order) +
           ": set the same");
  Impl& m = *impl_;
  Impl& from = *src.impl_;
  World& w = m.world;
  const double mass[2] = {w.walls.mass[0], w.walls.mass[1]};
  const double damping[2] = {w.walls.damping[0], w.walls.damping[1]};
  w.disks = from.world.disks;
  w.contacts = from.world.contacts;
  w.walls = from.world.walls;
  // The walls' inertia and damping are this scene's (walls.mass_rows, damping_ratio).
  for (int k = 0; k < 2; ++k) w.walls.mass[k] = mass[k], w.walls.damping[k] = damping[k];
  w.steps = from.world.steps;
  w.clock.time = from.world.clock.time;
  configure_world(w, scene_, scales_);
  m.from_prepared = true;
}

void Simulation::prepare(const std::function<bool(double)>& progress) {
  Impl& m = *impl_;
  if (m.prepared) return;
  if (m.from_prepared) {  // prep.start = as_prepared: at rest at P0 already
    begin_loading();
    return;
  }
  if (scene_.prep.phi_target > 0.0) {
    prepare_to_solid_fraction(progress);
    return;
  }
  World& w = m.world;
  const double ts = scales_.t_s;
  const double p0 = scene_.loading.p0 * scene_.contact.k_n;
  w.drag = scene_.prep.global_damping / ts;
  w.ledger = false;
  const long long check_every = check_period(scales_);
  const double ke_scale = static_cast<double>(w.disks.size()) * p0 * m.r_mean * m.r_mean;
  const double t_begin = w.clock.time;
  // To rest at P0 (ramped over p0_ramp on the first pass): the documented
  // criteria held for rest_hold.
  auto relax = [&](const char* stage, bool ramped) {
    w.start(scene_.integration.integrator, scales_.dt);
    double rest_since = -1.0;
    const double t_stage = w.clock.time;
    for (long long s = 0;; ++s) {
      const double t = (w.clock.time - t_stage) / ts;
      const double ramp = ramped ? std::min(1.0, t / scene_.prep.p0_ramp) : 1.0;
      w.walls.sigma[0] = w.walls.sigma[1] = p0 * ramp;
      w.scan_with_step = s % check_every == 0;  // check_world follows this step
      w.step();
      if (s % check_every) continue;
      check_world(w, "preparation", run_limits(m, scene_));
      const double tn = (w.clock.time - t_begin) / ts;
      const bool quiet = w.kinetic_energy() < scene_.prep.rest_ke * ke_scale;
      const bool loaded = ramp >= 1.0 && std::fabs(m.wall_stress(0) / p0 - 1.0) < scene_.prep.rest_stress &&
                          std::fabs(m.wall_stress(1) / p0 - 1.0) < scene_.prep.rest_stress;
      if (quiet && loaded) {
        if (rest_since < 0) rest_since = tn;
        if (tn - rest_since >= scene_.prep.rest_hold) return;
      } else {
        rest_since = -1.0;
      }
      if (progress && !progress(tn)) throw RunError("preparation aborted");
      if (tn > scene_.prep.max_time) {
        char msg[480];
        std::snprintf(msg, sizeof msg,
                      "preparation did not reach rest (%s) within prep.max_time = %g t_s (kinetic energy %.3g of "
                      "the threshold, wall stresses %.4f and %.4f P0); raise prep.max_time or prep.global_damping",
                      stage, scene_.prep.max_time, w.kinetic_energy() / (scene_.prep.rest_ke * ke_scale),
                      m.wall_stress(0) / p0, m.wall_stress(1) / p0);
        throw RunError(msg);
      }
    }
  };
  // Compression with the preparation's friction; then, when that differs,
  // the run's friction and rest again, so that loading starts from a state in
  // equilibrium with the law it is loaded under (springs built at prep.mu
  // above contact.mu are truncated here, not in the first loading step).
  const double mu_prep = scene_.prep.mu >= 0.0 ? scene_.prep.mu : scene_.contact.mu;
  w.law.mu = mu_prep;
  relax(mu_prep == scene_.contact.mu ? "compression" : "compression at prep.mu", true);
  if (mu_prep != scene_.contact.mu) {
    w.law.mu = scene_.contact.mu;
    relax("rest at contact.mu", false);
  }
  begin_loading();
}

// prep.phi_target: the same disks compressed again with another friction
// until the solid fraction is the one asked for. Phi falls monotonically with
// prep.mu up to the scatter of one compression (docs/model.md#preparation),
// so a bisection in [0, 1] finds it; the closest trial is kept whole.
void Simulation::prepare_to_solid_fraction(const std::function<bool(double)>& progress) {
  const double target = scene_.prep.phi_target, tol = scene_.prep.phi_tolerance;
  auto trial = [&](double mu) {
    Scene t = scene_;
    t.prep.phi_target = 0.0;
    t.prep.mu = mu;
    Simulation s(t);
    s.set_threads(impl_->world.threads, impl_->world.parallel_min_pairs);
    s.prepare(progress);
    return s;
  };
  Simulation dense = trial(0.0);
  Simulation best = std::move(dense);
  double best_err = std::fabs(best.prepared_state().phi - target);
  const double phi_max = best.prepared_state().phi;
  if (phi_max < target - tol) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "prep.phi_target = %g is above the densest these disks reach at this P0 (%.4f, frictionless "
                  "compression); lower it, or widen the radii (particles.radius_sd) or raise loading.p0",
                  target, phi_max);
    throw RunError(msg);
  }
  double lo = 0.0, hi = 1.0;  // Phi(lo) >= target >= Phi(hi) while bisecting
  if (best_err > tol) {
    Simulation loose = trial(1.0);
    const double phi_min = loose.prepared_state().phi;
    if (phi_min > target + tol) {
      char msg[400];
      std::snprintf(msg, sizeof msg,
                    "prep.phi_target = %g is below the loosest these disks reach at this P0 (%.4f, prep.mu = 1); "
                    "raise it, or narrow the radii or lower loading.p0",
                    target, phi_min);
      throw RunError(msg);
    }
    if (std::fabs(phi_min - target) < best_err) best_err = std::fabs(phi_min - target), best = std::move(loose);
    for (int k = 0; k < 8 && best_err > tol; ++k) {
      const double mu = 0.5 * (lo + hi);
      Simulation s = trial(mu);
      const double phi = s.prepared_state().phi;
      (phi > target ? lo : hi) = mu;
      if (std::fabs(phi - target) < best_err) best_err = std::fabs(phi - target), best = std::move(s);
    }
  }
  if (best_err > tol) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "prep.phi_target = %g: the closest of 10 compressions reached %.4f (prep.mu = %g), not within "
                  "prep.phi_tolerance = %g; raise the tolerance (one compression's scatter is about 0.001)",
                  target, best.prepared_state().phi, best.scene_.prep.mu, tol);
    throw RunError(msg);
  }
  // The chosen compression, under this scene (its target kept, the friction
  // that reached it recorded): a run of prep.mu = that, without a target,
  // prepares the same sample.
  const double chosen = best.scene_.prep.mu;
  auto sink = std::move(impl_->sink);
  scene_.prep.mu = chosen;
  const Scene keep = scene_;
  *this = std::move(best);
  scene_ = keep;
  impl_->sink = std::move(sink);
}

void Simulation::skip_preparation() {
  if (!impl_->prepared) begin_loading();
}

}  // namespace ratchet

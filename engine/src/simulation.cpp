// The protocol of docs/model.md §7 around a World, and the measurements of §8.
// This unit: the sample built from a scene, live updates, snapshots and the
// accessors; the rest of Simulation is in the units simulation_impl.h lists.
#include "ratchet/simulation.h"

#include <nlohmann/json.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <limits>
#include <numeric>

#include "generation.h"
#include "io/binary.h"
#include "ratchet/scene_io.h"
#include "simulation_impl.h"
#include "time_scales.h"

namespace ratchet {

std::vector<double> input_order(const Disks& d, const std::vector<double>& internal) {
  std::vector<double> out(internal.size());
  if (internal.size() == d.size())
    for (std::size_t k = 0; k < d.size(); ++k) out[static_cast<std::size_t>(d.id[k])] = internal[k];
  return out;
}

std::vector<double> input_radii(const Disks& d) { return input_order(d, d.r); }

Simulation::Simulation() : impl_(std::make_unique<Impl>()) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void configure_world(World& w, const Scene& sc, const TimeScales& ts) {
  ContactLaw& law = w.law;
  law.k_n = sc.contact.k_n;
  law.k_t = sc.contact.k_n * sc.contact.kt_over_kn;
  law.mu = sc.contact.mu;
  law.mu_wall = sc.contact.mu_wall;
  auto rate = [&](double inv_t) { return inv_t > 0.0 ? 1.0 / (inv_t * ts.t_s) : 0.0; };
  law.gamma_n = rate(sc.contact.inv_gamma_n);
  law.gamma_t = rate(sc.contact.inv_gamma_t);
  law.gamma_b = rate(sc.contact.inv_gamma_b);
  law.law = sc.contact.tangential;
  w.contacts.set_skin(sc.integration.skin * sc.particles.radius_mean);
  w.threads = sc.integration.threads;
}

Simulation::Simulation(const Scene& scene) : scene_(scene), impl_(std::make_unique<Impl>()) {
  validate(scene_);
  Packing k = initial_packing(scene_.particles);
  scales_ = scales_for(scene_, k.r);
  // Checked in input order, so that the message names the disks as the file lists them.
  const DeepPair deep = deepest_overlap(k.x, k.y, k.r);
  if (deep.i >= 0) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "particles.packing '%s': disks %d and %d (radii %g and %g m) overlap by %g m, more than the "
                  "smaller radius (one is pushed into the other); a packing must start with overlaps below the "
                  "smaller radius of each pair: move them apart or regenerate it with `ratchet prepare`",
                  scene_.particles.packing.c_str(), deep.i, deep.j, k.r[deep.i], k.r[deep.j], deep.overlap);
    throw std::invalid_argument(msg);
  }
  Impl& m = *impl_;
  World& w = m.world;
  m.density = scene_.particles.density;
  const std::size_t n = k.r.size();
  w.disks.resize(n);  // ids: the identity (disk_order = input)
  if (scene_.integration.disk_order == DiskOrder::spatial) w.disks.id = spatial_order(k);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = static_cast<std::size_t>(w.disks.id[i]);  // internal disk i is input disk a
    const double mass = m.density * M_PI * k.r[a] * k.r[a];
    w.disks.r[i] = k.r[a];
    w.disks.inv_m[i] = 1.0 / mass;
    w.disks.inv_I[i] = 2.0 / (mass * k.r[a] * k.r[a]);
    w.disks.x[i] = k.x[a];
    w.disks.y[i] = k.y[a];
  }
  m.r_mean = std::accumulate(k.r.begin(), k.r.end(), 0.0) / static_cast<double>(n);
  w.walls.L[0] = k.w;
  w.walls.L[1] = k.h;
  // Wall mass: mass_rows rows of mean disks along the expected final box edge;
  // damping: damping_ratio of critical against a stiffness k_n (docs/model.md §4.2).
  const double m_mean = mean_mass(k.r, m.density);
  double area = 0.0;
  for (double r : k.r) area += M_PI * r * r;
  const double edge = std::sqrt(area / 0.84);
  for (int a = 0; a < 2; ++a) {
    w.walls.mass[a] = scene_.walls.mass_rows * edge / (2.0 * scene_.particles.radius_mean) * m_mean;
    w.walls.damping[a] = 2.0 * scene_.walls.damping_ratio * std::sqrt(scene_.contact.k_n * w.walls.mass[a]);
  }
  configure_world(w, scene_, scales_);
  w.ledger = scene_.output.energy;
  if (scene_.prep.start == PrepStart::as_prepared) adopt_prepared();
}

bool Simulation::prepared() const { return impl_->prepared; }

RunLimits run_limits(const Simulation::Impl& m, const Scene& sc) {
  RunLimits l;
  l.kinetic_max = static_cast<double>(m.world.disks.size()) * sc.loading.p0 * sc.contact.k_n * m.r_mean * m.r_mean;
  return l;
}

PackingState Simulation::packing_state() const { return impl_->packing_state(scene_.analysis.rattler_contacts); }
const PackingState& Simulation::prepared_state() const { return impl_->prep_state; }

int Simulation::cycle() const { return impl_->cycle; }
long long Simulation::step_in_cycle() const { return impl_->cycle_step; }
double Simulation::loading_box(int k) const { return impl_->L0[k & 1]; }
double Simulation::time() const { return impl_->world.clock.time; }
const std::vector<CycleRecord>& Simulation::cycles() const { return impl_->records; }
Regime Simulation::regime() const { return classify(impl_->records, scene_.analysis); }
void Simulation::set_series_sink(std::function<void(const SeriesSample&)> sink) { impl_->sink = std::move(sink); }
const std::vector<EmbeddedContactDisplacement>& Simulation::contact_displacements() const {
  return impl_->contact_disp;
}
const std::vector<int>& Simulation::disk_ids() const { return impl_->world.disks.id; }
std::int64_t Simulation::total_steps() const { return impl_->world.steps; }
std::int64_t Simulation::contact_rebuilds() const { return impl_->world.contacts.builds; }
std::size_t Simulation::contact_history_size() const {
  return impl_->world.contacts.pairs.size() + impl_->world.contacts.walls.size();
}
int Simulation::threads() const { return impl_->world.threads; }
Simulation::TeamTimes Simulation::team_times() const {
  const World::TeamTimes w = impl_->world.team_times();
  TeamTimes t;
  if (impl_->world.threads > 1) t.shares = impl_->world.share_fractions();
  t.steps = w.steps;
  if (w.steps > 0) {
    for (std::uint64_t x : w.work) t.work_per_step.push_back(static_cast<double>(x) / static_cast<double>(w.steps));
    for (const auto& p : w.phase)
      t.phases_per_step.push_back({static_cast<double>(p[0]) / static_cast<double>(w.steps),
                                   static_cast<double>(p[1]) / static_cast<double>(w.steps),
                                   static_cast<double>(p[2]) / static_cast<double>(w.steps)});
    t.step = static_cast<double>(w.step) / static_cast<double>(w.steps);
  }
  return t;
}
void Simulation::reset_team_times() { impl_->world.reset_team_times(); }
void Simulation::set_threads(int t, int min_pairs) {
  scene_.integration.threads = t;
  impl_->world.threads = t;
  impl_->world.parallel_min_pairs = min_pairs;
}

const std::vector<std::string>& Simulation::branch_keys() {
  static const std::vector<std::string> k = {"name", "description", "contact.tangential", "contact.mu",
                                             "loading.delta_sigma", "loading.cycles", "output.checkpoint_every",
                                             "analysis (but samples_per_cycle)"};
  return k;
}

void Simulation::branch(const Scene& changed) {
  Impl& m = *impl_;
  if (!m.prepared || m.cycle_step != 0)
    throw std::invalid_argument("a run branches at a cycle's end of its loading (a checkpoint of a prepared run): "
                                "this state is " + std::string(m.prepared ? "inside a cycle" : "not prepared"));
  validate(changed);
  // Every key outside kBranchKeys must be the run's: compare the scenes' JSON
  // with those keys taken from the run.
  Scene same = changed;
  same.name = scene_.name, same.description = scene_.description;
  same.contact.tangential = scene_.contact.tangential, same.contact.mu = scene_.contact.mu;
  same.loading.delta_sigma = scene_.loading.delta_sigma, same.loading.cycles = scene_.loading.cycles;
  same.output.checkpoint_every = scene_.output.checkpoint_every;
  // The regime rule and the windows (not the samples per cycle: the cycle's
  // sample arrays are sized by it).
  const int samples = same.analysis.samples_per_cycle;
  same.analysis = scene_.analysis;
  same.analysis.samples_per_cycle = samples;
  same.integration.threads = scene_.integration.threads;
  const auto a = nlohmann::json::parse(scene_to_json(scene_)), b = nlohmann::json::parse(scene_to_json(same));
  for (const auto& [group, values] : a.items()) {
    if (!values.is_object()) continue;
    for (const auto& [key, v] : values.items())
      if (!b.contains(group) || !b[group].contains(key) || b[group][key] != v)
        throw std::invalid_argument(group + "." + key + " cannot change in a branch (only " +
                                    "contact.tangential, contact.mu, loading.delta_sigma, loading.cycles, "
                                    "output.checkpoint_every and analysis.* but samples_per_cycle can): start a new run with it instead");
  }
  const int threads = scene_.integration.threads;
  scene_ = changed;
  scene_.integration.threads = threads;
  configure_world(m.world, scene_, scales_);
  m.world.ledger = scene_.output.energy;
}

SeriesSample Simulation::sample() const {
  const Impl& m = *impl_;
  const World& w = m.world;
  const double p0 = scene_.loading.p0 * scene_.contact.k_n;
  SeriesSample s;
  s.t = w.clock.time;
  s.sigma1 = w.walls.sigma[0];
  s.sigma2 = w.walls.sigma[1];
  s.sigma1_wall = m.wall_stress(0);
  s.sigma2_wall = m.wall_stress(1);
  if (m.prepared) {
    s.eps1 = m.eps(0);
    s.eps2 = m.eps(1);
  }
  s.gamma = s.eps2 - s.eps1;
  s.q = (s.sigma2 - s.sigma1) / p0;
  s.sliding = m.sliding_fraction();
  s.kinetic = w.kinetic_energy();
  return s;
}

Snapshot Simulation::snapshot(bool with_contacts) const {
  const Impl& m = *impl_;
  const World& w = m.world;
  const Disks& d = w.disks;
  Snapshot s;
  s.time = w.clock.time;
  s.time_s = scales_.t_s;
  s.cycle = m.cycle;
  s.phase = m.prepared ? 1 : 0;
  s.box_w = w.walls.L[0];
  s.box_h = w.walls.L[1];
  s.sigma1 = w.walls.sigma[0];
  s.sigma2 = w.walls.sigma[1];
  s.sigma1_wall = m.wall_stress(0);
  s.sigma2_wall = m.wall_stress(1);
  s.p0 = scene_.loading.p0 * scene_.contact.k_n;
  s.embedded = m.contact_disp;
  s.ratchet = m.ratchet.last();
  s.ratchet_cycles = scene_.analysis.ratchet_cycles;
  // Every per-disk array in input order: internal disk k is input disk d.id[k].
  const std::size_t n = d.size();
  s.x = input_order(d, d.x), s.y = input_order(d, d.y), s.r = input_radii(d), s.phi = input_order(d, d.phi);
  s.vx = input_order(d, d.vx), s.vy = input_order(d, d.vy), s.omega = input_order(d, d.w);
  s.z.assign(n, 0);
  s.dx = input_order(d, m.field_dx);
  s.dy = input_order(d, m.field_dy);
  if (m.last_rattler.size() == n) {
    s.rattler.assign(n, 0);
    for (std::size_t k = 0; k < n; ++k) s.rattler[static_cast<std::size_t>(d.id[k])] = m.last_rattler[k];
  }
  for (const Pair& p : w.contacts.pairs) {
    if (!p.touching) continue;
    ++s.z[static_cast<std::size_t>(d.id[p.i])];
    ++s.z[static_cast<std::size_t>(d.id[p.j])];
    if (!with_contacts) continue;
    // i < j in input ids, the normal from j to i: the contact as it reads
    // in input order (f_t along t = (-n_y, n_x) keeps its sign when both
    // the ends and t swap).
    const bool flip = d.id[p.i] > d.id[p.j];
    const int a = flip ? p.j : p.i, b = flip ? p.i : p.j;
    const double dx = d.x[a] - d.x[b], dy = d.y[a] - d.y[b];
    const double dist = std::sqrt(dx * dx + dy * dy);
    const Lens g = lens(d.r[a], d.r[b], dist);
    SnapshotContact c;
    c.i = d.id[a];
    c.j = d.id[b];
    c.fn = p.fn;
    c.ft = p.ft;
    c.nx = dist > 0 ? dx / dist : 1.0;
    c.ny = dist > 0 ? dy / dist : 0.0;
    c.cx = d.x[a] - g.a_i * c.nx;
    c.cy = d.y[a] - g.a_i * c.ny;
    c.sliding = p.sliding;
    s.contacts.push_back(c);
  }
  // Listed by (i, j), then the wall contacts by (wall, disk), in input ids:
  // the order of the engine's own lists when it keeps the input order.
  std::sort(s.contacts.begin(), s.contacts.end(),
            [](const SnapshotContact& a, const SnapshotContact& b) { return a.i < b.i || (a.i == b.i && a.j < b.j); });
  if (with_contacts) {
    const std::size_t first_wall = s.contacts.size();
    for (const WallContact& wc : w.contacts.walls) {
      if (!wc.touching) continue;
      SnapshotContact c;
      c.i = d.id[wc.disk];
      c.j = -1 - wc.wall;
      c.fn = wc.fn;
      c.ft = wc.ft;
      const double nxs[4] = {1, 0, -1, 0}, nys[4] = {0, 1, 0, -1};
      c.nx = nxs[wc.wall];
      c.ny = nys[wc.wall];
      c.cx = d.x[wc.disk] - d.r[wc.disk] * c.nx;
      c.cy = d.y[wc.disk] - d.r[wc.disk] * c.ny;
      c.sliding = wc.sliding;
      s.contacts.push_back(c);
    }
    std::sort(s.contacts.begin() + static_cast<std::ptrdiff_t>(first_wall), s.contacts.end(),
              [](const SnapshotContact& a, const SnapshotContact& b) { return a.j > b.j || (a.j == b.j && a.i < b.i); });
  }
  return s;
}

void Simulation::update_scene(const Scene& next) {
  validate(next);
  const ParticleParams &a = scene_.particles, &b = next.particles;
  if (a.count != b.count || a.radius_mean != b.radius_mean || a.radius_sd != b.radius_sd ||
      a.radius_min != b.radius_min || a.radius_max != b.radius_max || a.seed != b.seed || a.density != b.density ||
      a.packing != b.packing)
    throw std::invalid_argument("particle parameters change the sample: they apply to a new sample only");
  if (next.integration.disk_order != scene_.integration.disk_order)
    throw std::invalid_argument("integration.disk_order changes the sample: it applies to a new sample only");
  Impl& m = *impl_;
  World& w = m.world;
  const TimeScales ts = scales_for(next, input_radii(w.disks));
  const bool restart_integrator = ts.dt != scales_.dt || next.integration.integrator != scene_.integration.integrator ||
                                  next.contact.mu != scene_.contact.mu;
  const bool new_period = ts.steps_per_cycle != scales_.steps_per_cycle;
  scene_ = next;
  scales_ = ts;
  configure_world(w, scene_, scales_);
  for (int k = 0; k < 2; ++k)
    w.walls.damping[k] = 2.0 * scene_.walls.damping_ratio * std::sqrt(scene_.contact.k_n * w.walls.mass[k]);
  if (m.prepared) {
    // A ledger switched on mid-cycle has no start values: this cycle reports none.
    if (scene_.output.energy && !w.ledger) m.e_kin0 = std::numeric_limits<double>::quiet_NaN();
    w.ledger = scene_.output.energy;
  }
  if (restart_integrator) w.start(scene_.integration.integrator, scales_.dt);
  if (new_period) m.cycle_step = 0;  // the cycle restarts with the new period
  if (m.prepared) m.count_loading_steps(scales_.steps_per_cycle);
}

std::uint64_t Simulation::state_hash() const {
  const World& w = impl_->world;
  const Disks& d = w.disks;
  std::uint64_t h = 1469598103934665603ull;
  for (const auto* v : {&d.x, &d.y, &d.phi, &d.vx, &d.vy, &d.w}) h = fnv1a(v->data(), v->size() * sizeof(double), h);
  h = fnv1a(w.walls.L, sizeof w.walls.L, h);
  h = fnv1a(w.walls.v, sizeof w.walls.v, h);
  for (const Pair& p : w.contacts.pairs) {
    h = fnv1a(&p.i, sizeof p.i, h);
    h = fnv1a(&p.j, sizeof p.j, h);
    h = fnv1a(&p.xi, sizeof p.xi, h);
  }
  h = fnv1a(&w.steps, sizeof w.steps, h);
  return h;
}

}  // namespace ratchet

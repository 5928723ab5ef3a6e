// The protocol of docs/model.md §7 around a World, and the measurements of §8.
#include "ratchet/simulation.h"

#include <nlohmann/json.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <cerrno>
#include <cstdio>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>

#include "io/binary.h"
#include "observe/cycle_analysis.h"
#include "observe/ratchet_contacts.h"
#include "ratchet/durable_file.h"
#include "ratchet/rattlers.h"
#include "ratchet/scene_io.h"
#include "run_checks.h"
#include "world.h"

namespace ratchet {

namespace {

constexpr char kMagic[8] = {'R', 'A', 'T', 'C', 'H', 'C', 'K', 'P'};
// 4: the ratchet-contact tracker, and the cycle records' ratchet columns.
// 3 (still read): the rattlers of the cycle so far and of the last one, and the cycle
// records' rattler columns. 2 (still read): the disks in the engine's
// internal order, followed by their input ids (integration.disk_order).
// 1 (still read): no ids, the disks in input order.
constexpr std::uint32_t kCheckpointFormat = 4;
constexpr std::uint32_t kOldestCheckpointFormat = 1;

// Gaussian radii from mt19937_64 (fully specified by the standard) through
// Box-Muller of our own: std::normal_distribution differs between libraries.
std::vector<double> generate_radii(const ParticleParams& p) {
  std::mt19937_64 rng(p.seed);
  auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); };
  std::vector<double> r;
  r.reserve(p.count);
  while (static_cast<int>(r.size()) < p.count) {
    const double u1 = uniform(), u2 = uniform();
    const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    const double rel = 1.0 + p.radius_sd * g;
    if (rel >= p.radius_min && rel <= p.radius_max) r.push_back(rel * p.radius_mean);
  }
  return r;
}

std::uint64_t bounded(std::mt19937_64& rng, std::uint64_t n) {  // unbiased, in [0, n)
  const std::uint64_t limit = ~0ull - (~0ull % n);
  std::uint64_t v;
  do v = rng();
  while (v >= limit);
  return v % n;
}

// CycleRecord as checkpoint formats 1 and 2 stored it: the same fields up to
// imbalance (a prefix of today's layout).
struct CycleRecordFormat2 {
  double v[24];
};
static_assert(offsetof(CycleRecord, imbalance) + sizeof(double) == sizeof(CycleRecordFormat2));
// And as format 3 stored it: up to overlap_mean.
struct CycleRecordFormat3 {
  double v[27];
};
static_assert(offsetof(CycleRecord, overlap_mean) + sizeof(double) == sizeof(CycleRecordFormat3));

struct Packing {
  std::vector<double> x, y, r;
  double w = 0.0, h = 0.0;
};

// Disks on random sites of a square grid, no overlaps, at roughly the scene's
// initial solid fraction.
Packing loose_packing(const ParticleParams& p) {
  Packing k;
  k.r = generate_radii(p);
  const int n = p.count;
  const double area = std::accumulate(k.r.begin(), k.r.end(), 0.0, [](double s, double r) { return s + M_PI * r * r; });
  const double rmax = *std::max_element(k.r.begin(), k.r.end());
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double spacing = std::max(std::sqrt(area / p.initial_solid_fraction) / side, 2.0 * rmax * 1.001);
  k.w = k.h = side * spacing;
  std::vector<int> sites(static_cast<std::size_t>(side) * side);
  std::iota(sites.begin(), sites.end(), 0);
  std::mt19937_64 rng(p.seed ^ 0x9e3779b97f4a7c15ull);
  for (std::size_t a = sites.size() - 1; a > 0; --a) std::swap(sites[a], sites[bounded(rng, a + 1)]);
  for (int i = 0; i < n; ++i) {
    k.x.push_back((sites[i] % side + 0.5) * spacing);
    k.y.push_back((sites[i] / side + 0.5) * spacing);
  }
  return k;
}


Packing initial_packing(const ParticleParams& p) {
  if (p.packing.empty()) return loose_packing(p);
  Packing k;
  if (is_checkpoint(p.packing)) {
    Simulation s = Simulation::load_checkpoint(p.packing);
    const Snapshot snap = s.snapshot(false);
    k.x = snap.x, k.y = snap.y, k.r = snap.r, k.w = snap.box_w, k.h = snap.box_h;
  } else {
    const PackingFile f = read_packing(p.packing);
    k.x = f.x, k.y = f.y, k.r = f.r, k.w = f.box_w, k.h = f.box_h;
  }
  if (static_cast<int>(k.r.size()) != p.count) {
    throw std::invalid_argument("particles.packing '" + p.packing + "' holds " + std::to_string(k.r.size()) +
                                " disks but particles.count = " + std::to_string(p.count) +
                                ": set particles.count to " + std::to_string(k.r.size()));
  }
  return k;
}

// The internal order of integration.disk_order = spatial: the disks sorted
// by the Morton code of their centre on a 2^16 x 2^16 grid of square cells
// over the box, ties (never in practice) in input order. Contiguous indices
// are then close in space: the pair loop's reads of both disks stay in cache
// and a thread's contiguous share of disks is a compact region. Depends on
// the positions only: the same for every thread count and machine.
std::vector<int> spatial_order(const Packing& k) {
  const double scale = 65536.0 / std::max(k.w, k.h);
  auto cell = [&](double v) -> std::uint32_t {
    const double c = std::floor(v * scale);
    if (!(c > 0.0)) return 0;  // also NaN (cannot come from a packing; never out of range)
    return c >= 65535.0 ? 65535u : static_cast<std::uint32_t>(c);
  };
  auto spread = [](std::uint32_t v) -> std::uint64_t {  // bit b to bit 2b
    std::uint64_t u = v;
    u = (u | (u << 8)) & 0x00ff00ffull;
    u = (u | (u << 4)) & 0x0f0f0f0full;
    u = (u | (u << 2)) & 0x33333333ull;
    u = (u | (u << 1)) & 0x55555555ull;
    return u;
  };
  const std::size_t n = k.r.size();
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = spread(cell(k.x[i])) | (spread(cell(k.y[i])) << 1);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  return order;
}

// A per-disk array in input order (internal disk k is input disk d.id[k]);
// empty unless it has one value per disk (a record not kept).
std::vector<double> input_order(const Disks& d, const std::vector<double>& internal) {
  std::vector<double> out(internal.size());
  if (internal.size() == d.size())
    for (std::size_t k = 0; k < d.size(); ++k) out[static_cast<std::size_t>(d.id[k])] = internal[k];
  return out;
}

// The disks' radii in input order: every sum over them that shapes the run
// (t_s, hence dt; the mean radius) is taken in that order, so that it comes
// out the same whatever the internal order, and equal to the constructor's.
std::vector<double> input_radii(const Disks& d) { return input_order(d, d.r); }

double mean_mass(const std::vector<double>& r, double density) {
  double s = 0.0;
  for (double v : r) s += density * M_PI * v * v;
  return s / static_cast<double>(r.size());
}

// Steps between the run checks (check_world): one t_s = sqrt(m / k_n), a
// contact's time scale, so a blow-up is caught within the contact time it
// began in.
long long check_period(const TimeScales& t) {
  return std::max(1LL, static_cast<long long>(std::llround(t.t_s / t.dt)));
}

TimeScales scales_for(const Scene& sc, const std::vector<double>& radii) {
  TimeScales t;
  const double kn = sc.contact.k_n, kt = sc.contact.k_n * sc.contact.kt_over_kn;
  t.t_s = std::sqrt(mean_mass(radii, sc.particles.density) / kn);
  const double rmin = *std::min_element(radii.begin(), radii.end());
  const double m_min = sc.particles.density * M_PI * rmin * rmin;
  // Two smallest disks: normal mode with k_eff = k_n chord / L_c <= k_n and
  // m_eff = m/2; tangential mode through the rims, 1/m_eff = 2/m + 2 R^2/I = 6/m.
  const double w_n = std::sqrt(2.0 * kn / m_min);
  const double w_t = (sc.contact.mu > 0 || sc.contact.mu_wall > 0) ? std::sqrt(6.0 * kt / m_min) : 0.0;
  t.omega_max = std::max(w_n, w_t);
  t.dt_bound = TimeIntegrator::stability_limit(sc.integration.integrator) / t.omega_max;
  double dt = sc.integration.dt > 0.0 ? sc.integration.dt : sc.integration.dt_fraction * t.dt_bound;
  if (dt > t.dt_bound * (1.0 + 1e-12)) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "integration.dt = %.6g s exceeds the stability bound %.6g s of %s for this scene "
                  "(%.4g / omega_max, omega_max = %.6g 1/s from the smallest disk); use dt <= %.6g s or "
                  "integration.dt_fraction <= 1",
                  dt, t.dt_bound, to_string(sc.integration.integrator),
                  TimeIntegrator::stability_limit(sc.integration.integrator), t.omega_max, t.dt_bound);
    throw std::invalid_argument(msg);
  }
  // Whole steps per cycle, a multiple of everything sampled within it.
  const long long a = sc.analysis.samples_per_cycle, b = sc.output.series_per_cycle;
  const long long unit = std::lcm(std::lcm(a, b), 2LL);
  const double period = sc.loading.t0 * t.t_s;
  const double units = std::ceil(period / dt / static_cast<double>(unit));
  // Radii of wildly different sizes (a packing file or checkpoint may hold
  // any) make t_s, from the mean mass, huge against the smallest disk's step:
  // refuse before the count overflows (found by fuzz_checkpoint under UBSan).
  if (!(units * static_cast<double>(unit) <= 1e12)) {
    char msg[400];
    std::snprintf(msg, sizeof msg,
                  "one loading cycle (t0 = %g t_s = %.6g s) would take %.3g steps of dt = %.6g s: the smallest disk "
                  "(radius %.6g m) is far too small against the mean one; check the radii of the packing",
                  sc.loading.t0, period, units * static_cast<double>(unit), dt, rmin);
    throw std::invalid_argument(msg);
  }
  t.steps_per_cycle = static_cast<long long>(units) * unit;
  t.dt = period / static_cast<double>(t.steps_per_cycle);
  return t;
}

}  // namespace

bool is_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char m[8] = {};
  f.read(m, 8);
  return f && std::equal(m, m + 8, kMagic);
}

struct Simulation::Impl {
  World world;
  double density = 0.0;
  double r_mean = 0.0;
  bool prepared = false;
  double L0[2] = {0.0, 0.0};
  int cycle = 0;
  long long cycle_step = 0;
  std::vector<CycleRecord> records;
  std::function<void(const SeriesSample&)> sink;

  // The current cycle.
  std::vector<CycleSample> samples;
  double eps_peak[2] = {0.0, 0.0};
  double e_kin0 = 0.0, e_el0 = 0.0;
  EnergyAccumulators acc0;
  std::vector<double> x_start, y_start;       // fields
  std::vector<double> field_dx, field_dy;     // last completed cycle
  struct Embedded {
    int i, j;
    double cx, cy, pix, piy, pjx, pjy;
  };
  std::vector<Embedded> embedded;
  std::vector<EmbeddedContactDisplacement> contact_disp;
  // Rattlers (internal order): of the cycle so far (any of its samples), and
  // of the last completed cycle (what its displacement field is read with).
  std::vector<std::uint8_t> cycle_rattler, last_rattler;
  PackingState prep_state;      // at the start of cyclic loading
  RatchetTracker ratchet;       // ratchet contacts (docs/model.md §8.10)
  bool from_prepared = false;   // prep.start = as_prepared: the state is the checkpoint's

  // The rattlers at this instant (internal order).
  std::vector<std::uint8_t> rattlers_now(int min_contacts) const {
    std::vector<int> ci, cj, wall(world.disks.size(), 0);
    for (const Pair& p : world.contacts.pairs)
      if (p.touching && p.fn > 0.0) ci.push_back(p.i), cj.push_back(p.j);
    for (const WallContact& c : world.contacts.walls)
      if (c.touching && c.fn > 0.0) ++wall[static_cast<std::size_t>(c.disk)];
    return find_rattlers(static_cast<int>(world.disks.size()), ci, cj, wall, min_contacts);
  }
  PackingState packing_state(int min_contacts) const {
    const Disks& d = world.disks;
    PackingState st;
    const std::vector<std::uint8_t> rat = rattlers_now(min_contacts);
    double area = 0.0;
    for (double r : d.r) area += M_PI * r * r;
    st.phi = area / (world.walls.L[0] * world.walls.L[1]);
    long long touching = 0, backbone = 0;
    double overlap = 0.0, lens_area = 0.0;
    for (const Pair& p : world.contacts.pairs) {
      if (!p.touching) continue;
      ++touching;
      if (!rat[static_cast<std::size_t>(p.i)] && !rat[static_cast<std::size_t>(p.j)]) ++backbone;
      const double dist = std::hypot(d.x[p.i] - d.x[p.j], d.y[p.i] - d.y[p.j]);
      overlap += d.r[p.i] + d.r[p.j] - dist;
      lens_area += lens(d.r[p.i], d.r[p.j], dist).area;
    }
    // Disk-wall overlaps stay in: the walls' segments are outside the box.
    st.phi_net = (area - lens_area) / (world.walls.L[0] * world.walls.L[1]);
    for (std::uint8_t v : rat) st.rattlers += v;
    const auto n = static_cast<double>(d.size());
    st.z = 2.0 * static_cast<double>(touching) / n;
    const double n_nr = n - st.rattlers;
    st.z_nr = n_nr > 0 ? 2.0 * static_cast<double>(backbone) / n_nr : 0.0;
    st.rattler_fraction = st.rattlers / n;
    st.overlap_mean = touching ? overlap / static_cast<double>(touching) / r_mean : 0.0;
    return st;
  }
  void add_rattlers(const Scene& sc) {
    const std::vector<std::uint8_t> now = rattlers_now(sc.analysis.rattler_contacts);
    if (cycle_rattler.size() != now.size()) cycle_rattler.assign(now.size(), 0);
    for (std::size_t k = 0; k < now.size(); ++k) cycle_rattler[k] |= now[k];
  }

  RatchetTracker::Law ratchet_law() const { return {world.law.law, world.law.k_t}; }
  double eps(int k) const { return (L0[k] - world.walls.L[k]) / L0[k]; }
  double wall_stress(int k) const { return world.walls.f_disks[k] / world.walls.L[1 - k]; }
  double sliding_fraction() const {
    long long touching = 0, sliding = 0;
    for (const Pair& p : world.contacts.pairs) touching += p.touching, sliding += p.sliding;
    return touching ? static_cast<double>(sliding) / static_cast<double>(touching) : 0.0;
  }
};


Simulation::Simulation() : impl_(std::make_unique<Impl>()) {}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

TimeScales Simulation::time_scales(const Scene& scene) {
  return scales_for(scene, initial_packing(scene.particles).r);
}

static void configure_world(World& w, const Scene& sc, const TimeScales& ts) {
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
  w.time = from.world.time;
  configure_world(w, scene_, scales_);
  m.from_prepared = true;
}

bool Simulation::prepared() const { return impl_->prepared; }

// The failure checks (run_checks.h), every ~t_s of simulated time.
static RunLimits run_limits(const Simulation::Impl& m, const Scene& sc) {
  RunLimits l;
  l.kinetic_max = static_cast<double>(m.world.disks.size()) * sc.loading.p0 * sc.contact.k_n * m.r_mean * m.r_mean;
  return l;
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
  const double t_begin = w.time;
  // To rest at P0 (ramped over p0_ramp on the first pass): the documented
  // criteria held for rest_hold.
  auto relax = [&](const char* stage, bool ramped) {
    w.start(scene_.integration.integrator, scales_.dt);
    double rest_since = -1.0;
    const double t_stage = w.time;
    for (long long s = 0;; ++s) {
      const double t = (w.time - t_stage) / ts;
      const double ramp = ramped ? std::min(1.0, t / scene_.prep.p0_ramp) : 1.0;
      w.walls.sigma[0] = w.walls.sigma[1] = p0 * ramp;
      w.scan_with_step = s % check_every == 0;  // check_world follows this step
      w.step();
      if (s % check_every) continue;
      check_world(w, "preparation", run_limits(m, scene_));
      const double tn = (w.time - t_begin) / ts;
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

void Simulation::begin_loading() {
  Impl& m = *impl_;
  World& w = m.world;
  const double p0 = scene_.loading.p0 * scene_.contact.k_n;
  // The reference box of the strains, and the cyclic phase's clock.
  w.drag = 0.0;
  w.ledger = scene_.output.energy;
  w.energy = {};
  w.time = 0.0;
  w.walls.sigma[0] = w.walls.sigma[1] = p0;
  w.start(scene_.integration.integrator, scales_.dt);
  m.L0[0] = w.walls.L[0];
  m.L0[1] = w.walls.L[1];
  m.prepared = true;
  m.cycle = 0;
  m.cycle_step = 0;
  m.prep_state = m.packing_state(scene_.analysis.rattler_contacts);
}

PackingState Simulation::packing_state() const { return impl_->packing_state(scene_.analysis.rattler_contacts); }
const PackingState& Simulation::prepared_state() const { return impl_->prep_state; }

static void begin_cycle(Simulation::Impl& m, const Scene& sc) {
  World& w = m.world;
  m.samples.clear();
  const double p0 = sc.loading.p0 * sc.contact.k_n;
  m.samples.push_back({(m.wall_stress(1) - m.wall_stress(0)) / p0, m.eps(1) - m.eps(0), m.sliding_fraction()});
  m.cycle_rattler.assign(w.disks.size(), 0);
  m.add_rattlers(sc);
  m.ratchet.begin_cycle(w.disks, w.contacts, m.ratchet_law());
  if (w.ledger) {
    m.e_kin0 = w.kinetic_energy();
    m.e_el0 = w.elastic_energy();
    m.acc0 = w.energy;
  }
  // What is recorded at the cycle's start decides what its end computes: a
  // record switched on mid-cycle (update_scene) starts with the next cycle.
  m.x_start.clear();
  m.y_start.clear();
  m.embedded.clear();
  if (sc.output.fields) {
    m.x_start = w.disks.x;
    m.y_start = w.disks.y;
  }
  if (sc.output.contact_displacements) {
    const Disks& d = w.disks;
    for (const Pair& p : w.contacts.pairs) {
      if (!p.touching) continue;
      const double dx = d.x[p.i] - d.x[p.j], dy = d.y[p.i] - d.y[p.j];
      const double dist = std::sqrt(dx * dx + dy * dy);
      const Lens g = lens(d.r[p.i], d.r[p.j], dist);
      const double nx = dist > 0 ? dx / dist : 1.0, ny = dist > 0 ? dy / dist : 0.0;
      const double cx = d.x[p.i] - g.a_i * nx, cy = d.y[p.i] - g.a_i * ny;
      // Body-frame coordinates of the contact point in each disk.
      auto body = [&](int k, double& bx, double& by) {
        const double c = std::cos(d.phi[k]), s = std::sin(d.phi[k]);
        const double rx = cx - d.x[k], ry = cy - d.y[k];
        bx = c * rx + s * ry;
        by = -s * rx + c * ry;
      };
      Simulation::Impl::Embedded e{p.i, p.j, cx, cy, 0, 0, 0, 0};
      body(p.i, e.pix, e.piy);
      body(p.j, e.pjx, e.pjy);
      m.embedded.push_back(e);
    }
  }
}

static void end_cycle_fields(Simulation::Impl& m, const Scene& sc) {
  const Disks& d = m.world.disks;
  // The last completed cycle's records, or none: never an older cycle's.
  // Sizes checked: fields switched on mid-cycle have no start positions yet.
  m.field_dx.clear();
  m.field_dy.clear();
  m.contact_disp.clear();
  if (sc.output.fields && m.x_start.size() == d.size() && m.y_start.size() == d.size()) {
    m.field_dx.resize(d.size());
    m.field_dy.resize(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) {
      m.field_dx[i] = d.x[i] - m.x_start[i];
      m.field_dy[i] = d.y[i] - m.y_start[i];
    }
  }
  if (sc.output.contact_displacements) {
    const auto& pairs = m.world.contacts.pairs;
    for (const auto& e : m.embedded) {
      auto it = std::lower_bound(pairs.begin(), pairs.end(), e, [](const Pair& p, const Simulation::Impl::Embedded& q) {
        return p.i < q.i || (p.i == q.i && p.j < q.j);
      });
      if (it == pairs.end() || it->i != e.i || it->j != e.j || !it->touching) continue;
      const double dx = d.x[e.i] - d.x[e.j], dy = d.y[e.i] - d.y[e.j];
      const double dist = std::sqrt(dx * dx + dy * dy);
      const Lens g = lens(d.r[e.i], d.r[e.j], dist);
      const double nx = dist > 0 ? dx / dist : 1.0, ny = dist > 0 ? dy / dist : 0.0;
      const double cx = d.x[e.i] - g.a_i * nx, cy = d.y[e.i] - g.a_i * ny;
      auto world_point = [&](int k, double bx, double by, double& px, double& py) {
        const double c = std::cos(d.phi[k]), s = std::sin(d.phi[k]);
        px = d.x[k] + c * bx - s * by;
        py = d.y[k] + s * bx + c * by;
      };
      EmbeddedContactDisplacement out;
      out.cx = e.cx;
      out.cy = e.cy;
      double px, py;
      // s = s_0 - s_rb: the embedded point's displacement minus the contact point's.
      world_point(e.i, e.pix, e.piy, px, py);
      out.six = px - cx;
      out.siy = py - cy;
      world_point(e.j, e.pjx, e.pjy, px, py);
      out.sjx = px - cx;
      out.sjy = py - cy;
      // Outside, in input ids with i < j (the pair's two ends swap with them).
      out.i = d.id[e.i];
      out.j = d.id[e.j];
      if (out.i > out.j) {
        std::swap(out.i, out.j);
        std::swap(out.six, out.sjx);
        std::swap(out.siy, out.sjy);
      }
      m.contact_disp.push_back(out);
    }
    // In (i, j) order of the input ids, as the engine listed them before it reordered the disks.
    std::sort(m.contact_disp.begin(), m.contact_disp.end(),
              [](const EmbeddedContactDisplacement& a, const EmbeddedContactDisplacement& b) {
                return a.i < b.i || (a.i == b.i && a.j < b.j);
              });
  }
}

bool Simulation::step() {
  Impl& m = *impl_;
  if (!m.prepared) throw std::logic_error("Simulation::step() before prepare()");
  World& w = m.world;
  const long long spc = scales_.steps_per_cycle;
  if (m.cycle_step == 0) begin_cycle(m, scene_);
  const double p0 = scene_.loading.p0 * scene_.contact.k_n;
  // Loads at the end of the step: both integrators evaluate forces there.
  const long long k = m.cycle_step + 1;
  const double phase = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(spc);
  w.walls.sigma[0] = p0;
  w.walls.sigma[1] = p0 * (1.0 + 0.5 * scene_.loading.delta_sigma * (1.0 - std::cos(phase)));
  const long long check_every = check_period(scales_);
  w.scan_with_step = k % check_every == 0;  // check_world follows this step
  w.step();
  w.time = (static_cast<double>(m.cycle) * static_cast<double>(spc) + static_cast<double>(k)) * scales_.dt;
  m.cycle_step = k;

  const long long every = spc / scene_.analysis.samples_per_cycle;
  if (k % check_every == 0) check_world(w, "cyclic loading", run_limits(m, scene_));
  if (k % every == 0) {
    m.samples.push_back({(m.wall_stress(1) - m.wall_stress(0)) / p0, m.eps(1) - m.eps(0), m.sliding_fraction()});
    m.add_rattlers(scene_);
    m.ratchet.sample(w.disks, w.contacts, m.ratchet_law());
  }
  if (m.sink && k % (spc / scene_.output.series_per_cycle) == 0) m.sink(sample());
  if (2 * k == spc) {
    m.eps_peak[0] = m.eps(0);
    m.eps_peak[1] = m.eps(1);
  }
  if (k < spc) return false;

  CycleInput in;
  in.samples = std::move(m.samples);
  in.eps1_peak = m.eps_peak[0];
  in.eps2_peak = m.eps_peak[1];
  in.eps1_end = m.eps(0);
  in.eps2_end = m.eps(1);
  in.gamma0 = m.records.empty() ? 0.0 : m.records.back().gamma_p;
  in.delta_sigma = scene_.loading.delta_sigma;
  CycleRecord rec;
  rec.cycle = m.cycle + 1;
  rec.t = w.time;
  analyse_cycle(in, rec);
  const PackingState st = m.packing_state(scene_.analysis.rattler_contacts);
  rec.phi = st.phi;
  rec.z = st.z;
  rec.z_nr = st.z_nr;
  rec.overlap_mean = st.overlap_mean;
  for (std::uint8_t v : m.cycle_rattler) rec.rattlers += v;
  m.last_rattler = m.cycle_rattler;
  if (w.ledger && std::isfinite(m.e_kin0)) {  // e_kin0 is NaN when the ledger started mid-cycle
    rec.work = w.energy.boundary_work - m.acc0.boundary_work;
    rec.d_kinetic = w.kinetic_energy() - m.e_kin0;
    rec.d_elastic = w.elastic_energy() - m.e_el0;
    rec.friction = w.energy.friction - m.acc0.friction;
    rec.viscous = (w.energy.viscous - m.acc0.viscous) + (w.energy.drag - m.acc0.drag);
    rec.imbalance = rec.work - rec.d_kinetic - rec.d_elastic - rec.friction - rec.viscous;
  }
  end_cycle_fields(m, scene_);
  const int K = scene_.analysis.ratchet_cycles;
  const RatchetStats rs = m.ratchet.end_cycle(w.disks, scene_.analysis.ratchet_slip * m.r_mean, K);
  rec.ratchet_contacts = rs.count;
  rec.ratchet_dissipation = rs.dissipation_share;
  rec.ratchet_age = rs.mean_age;
  if (scene_.output.fields && !m.field_dx.empty())
    ratchet_at_cells(snapshot(false), w.disks, w.contacts, m.ratchet.last(), K, rec.ratchet_in_cells,
                     rec.contacts_in_cells);
  m.records.push_back(rec);
  ++m.cycle;
  m.cycle_step = 0;
  return true;
}

void Simulation::run_cycle() {
  while (!step()) {
  }
}

int Simulation::cycle() const { return impl_->cycle; }
long long Simulation::step_in_cycle() const { return impl_->cycle_step; }
double Simulation::loading_box(int k) const { return impl_->L0[k & 1]; }
double Simulation::time() const { return impl_->world.time; }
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
  s.t = w.time;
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
  s.time = w.time;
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

// ---------------------------------------------------------------- checkpoints

void Simulation::save_checkpoint(const std::string& path, const std::map<std::string, std::int64_t>& meta) const {
  const Impl& m = *impl_;
  const World& w = m.world;
  BinaryWriter b;
  b.buf.append(kMagic, 8);
  b.put(kCheckpointFormat);
  b.put_str(RATCHET_VERSION);
  b.put_str(scene_to_json(scene_));
  const Disks& d = w.disks;
  for (const auto* v : {&d.r, &d.inv_m, &d.inv_I, &d.x, &d.y, &d.phi, &d.vx, &d.vy, &d.w}) b.put_vec(*v);
  b.put_vec(d.id);
  b.put(w.walls);
  b.put_vec(w.contacts.pairs);
  b.put_vec(w.contacts.walls);
  b.put_vec(w.contacts.ref_x);
  b.put_vec(w.contacts.ref_y);
  b.put(w.contacts.ref_L[0]);
  b.put(w.contacts.ref_L[1]);
  b.put(w.contacts.builds);
  b.put_vec(w.contacts.incident_start);
  b.put_vec(w.contacts.incident);
  b.put(static_cast<std::int32_t>(w.integrator_kind()));
  b.put(w.has_integrator() ? w.law.dt : scales_.dt);
  // No integrator yet before the preparation starts: an empty state.
  b.put_vec(w.has_integrator() ? w.integrator().save() : std::vector<double>{});
  b.put(w.drag);
  b.put(w.energy);
  b.put(w.time);
  b.put(w.steps);
  b.put(static_cast<std::uint8_t>(m.prepared));
  b.put(m.L0[0]);
  b.put(m.L0[1]);
  b.put(m.cycle);
  b.put(m.cycle_step);
  b.put_vec(m.records);
  b.put_vec(m.samples);
  b.put(m.eps_peak[0]);
  b.put(m.eps_peak[1]);
  b.put(m.e_kin0);
  b.put(m.e_el0);
  b.put(m.acc0);
  b.put_vec(m.x_start);
  b.put_vec(m.y_start);
  b.put_vec(m.field_dx);
  b.put_vec(m.field_dy);
  b.put_vec(m.embedded);
  b.put_vec(m.contact_disp);
  b.put_vec(m.cycle_rattler);
  b.put_vec(m.last_rattler);
  b.put(m.prep_state);
  m.ratchet.save(b);
  b.put<std::uint64_t>(meta.size());
  for (const auto& [k, v] : meta) {
    b.put_str(k);
    b.put(v);
  }
  b.put(fnv1a(b.buf.data(), b.buf.size()));

  write_file_durably(path, b.buf, "checkpoint");
}

Simulation Simulation::load_checkpoint(const std::string& path, std::map<std::string, std::int64_t>* meta) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open checkpoint '" + path + "': " + std::strerror(errno));
  std::string data((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw std::runtime_error("cannot read checkpoint '" + path + "': " + std::strerror(errno));
  return load_checkpoint_data(data, "checkpoint '" + path + "'", meta);
}

Simulation Simulation::load_checkpoint_data(const std::string& data, const std::string& what,
                                            std::map<std::string, std::int64_t>* meta) {
  if (data.size() < 8 + 4 + 8 + 8 || !std::equal(kMagic, kMagic + 8, data.data()))
    throw std::runtime_error(what + " is not a Ratchet checkpoint (or is truncated to " + std::to_string(data.size()) +
                             " bytes)");
  // The header first: a file of another version is named as such, even when
  // its layout (or its checksum) differs from ours.
  BinaryReader b(data, what);
  for (int k = 0; k < 8; ++k) b.get<char>();
  const auto format = b.get<std::uint32_t>();
  std::string version = "?";
  {
    BinaryReader peek = b;
    const auto len = peek.get<std::uint64_t>();
    if (len <= 64 && len <= data.size() - peek.pos()) version = data.substr(peek.pos(), len);
  }
  const bool same_version =
      format >= kOldestCheckpointFormat && format <= kCheckpointFormat && version == RATCHET_VERSION;
  const std::string other = " was written by Ratchet " + version + " (checkpoint format " + std::to_string(format) +
                            "); this is Ratchet " RATCHET_VERSION " (formats " +
                            std::to_string(kOldestCheckpointFormat) + " to " + std::to_string(kCheckpointFormat) + ")";
  std::uint64_t stored;
  std::memcpy(&stored, data.data() + data.size() - 8, 8);
  if (fnv1a(data.data(), data.size() - 8) != stored) {
    if (!same_version) throw std::runtime_error(what + other + ", or it is damaged: resume it with the version that "
                                                "wrote it, or use an intact checkpoint");
    throw std::runtime_error(what + " is truncated or corrupted (checksum mismatch); nothing was loaded: use an "
                             "intact copy, or start the run again");
  }
  if (!same_version) throw std::runtime_error(what + other + ": resume it with the version that wrote it");
  b.get_str();
  Simulation s;
  s.scene_ = parse_scene(b.get_str(), what);
  Impl& m = *s.impl_;
  World& w = m.world;
  Disks& d = w.disks;
  for (auto* v : {&d.r, &d.inv_m, &d.inv_I, &d.x, &d.y, &d.phi, &d.vx, &d.vy, &d.w}) *v = b.get_vec<double>();
  const std::size_t n = d.r.size();
  for (auto* v : {&d.inv_m, &d.inv_I, &d.x, &d.y, &d.phi, &d.vx, &d.vy, &d.w})
    if (v->size() != n) b.fail("disk arrays of different lengths");
  if (n == 0 || static_cast<int>(n) != s.scene_.particles.count) b.fail("disk count does not match its scene");
  if (format >= 2) {
    d.id = b.get_vec<int>();
    std::vector<std::uint8_t> seen(n, 0);
    if (d.id.size() != n) b.fail("its disk ids do not match its disk count");
    for (int v : d.id) {
      if (v < 0 || v >= static_cast<int>(n) || seen[static_cast<std::size_t>(v)]) b.fail("its disk ids are not a permutation");
      seen[static_cast<std::size_t>(v)] = 1;
    }
  } else {
    // Format 1 kept the disks in input order, which its scene (without the
    // key, hence read as the default) must then say: a run made from it
    // again reproduces it.
    d.id.resize(n);
    std::iota(d.id.begin(), d.id.end(), 0);
    s.scene_.integration.disk_order = DiskOrder::input;
  }
  d.fx.assign(n, 0.0);
  d.fy.assign(n, 0.0);
  d.tq.assign(n, 0.0);
  w.walls = b.get<Walls>();
  w.contacts.pairs = b.get_vec<Pair>();
  w.contacts.walls = b.get_vec<WallContact>();
  for (const Pair& p : w.contacts.pairs)
    if (p.i < 0 || p.j <= p.i || p.j >= static_cast<int>(n)) b.fail("a contact names a disk that does not exist");
  for (const WallContact& c : w.contacts.walls)
    if (c.disk < 0 || c.disk >= static_cast<int>(n) || c.wall < 0 || c.wall > 3) b.fail("a wall contact is invalid");
  w.contacts.ref_x = b.get_vec<double>();
  w.contacts.ref_y = b.get_vec<double>();
  w.contacts.ref_L[0] = b.get<double>();
  w.contacts.ref_L[1] = b.get<double>();
  w.contacts.builds = b.get<std::int64_t>();
  w.contacts.incident_start = b.get_vec<int>();
  w.contacts.incident = b.get_vec<int>();
  // Either never built (a sample saved before its first step) or complete.
  const bool never_built = w.contacts.incident_start.empty() && w.contacts.incident.empty() &&
                           w.contacts.pairs.empty() && w.contacts.walls.empty() && w.contacts.ref_x.empty() &&
                           w.contacts.ref_y.empty();
  if (!never_built && (w.contacts.incident_start.size() != n + 1 ||
                       w.contacts.incident.size() != 2 * w.contacts.pairs.size() || w.contacts.ref_x.size() != n ||
                       w.contacts.ref_y.size() != n))
    b.fail("contact list arrays are inconsistent");
  for (int v : w.contacts.incident)
    if (v < 0 || v >= static_cast<int>(w.contacts.pairs.size())) b.fail("contact index out of range");
  for (std::size_t i = 0; i < n && !never_built; ++i)
    if (w.contacts.incident_start[i] > w.contacts.incident_start[i + 1] || w.contacts.incident_start[0] != 0 ||
        w.contacts.incident_start[n] != static_cast<int>(w.contacts.incident.size()))
      b.fail("contact index ranges are inconsistent");
  const auto kind = static_cast<Integrator>(b.get<std::int32_t>());
  if (kind != Integrator::gear5 && kind != Integrator::verlet) b.fail("unknown integrator");
  const double dt = b.get<double>();
  const std::vector<double> blob = b.get_vec<double>();
  w.drag = b.get<double>();
  w.energy = b.get<EnergyAccumulators>();
  w.time = b.get<double>();
  w.steps = b.get<std::int64_t>();
  m.prepared = b.get<std::uint8_t>() != 0;
  m.L0[0] = b.get<double>();
  m.L0[1] = b.get<double>();
  m.cycle = b.get<int>();
  m.cycle_step = b.get<long long>();
  if (format >= 4) {
    m.records = b.get_vec<CycleRecord>();
  } else if (format == 3) {  // the records before the ratchet columns
    for (const auto& old : b.get_vec<CycleRecordFormat3>()) {
      CycleRecord r;
      std::memcpy(static_cast<void*>(&r), &old, sizeof old);
      m.records.push_back(r);
    }
  } else {  // the records before the rattler columns
    for (const auto& old : b.get_vec<CycleRecordFormat2>()) {
      CycleRecord r;
      std::memcpy(static_cast<void*>(&r), &old, sizeof old);
      m.records.push_back(r);
    }
  }
  m.samples = b.get_vec<CycleSample>();
  m.eps_peak[0] = b.get<double>();
  m.eps_peak[1] = b.get<double>();
  m.e_kin0 = b.get<double>();
  m.e_el0 = b.get<double>();
  m.acc0 = b.get<EnergyAccumulators>();
  m.x_start = b.get_vec<double>();
  m.y_start = b.get_vec<double>();
  m.field_dx = b.get_vec<double>();
  m.field_dy = b.get_vec<double>();
  m.embedded = b.get_vec<Impl::Embedded>();
  m.contact_disp = b.get_vec<EmbeddedContactDisplacement>();
  if (format >= 3) {
    m.cycle_rattler = b.get_vec<std::uint8_t>();
    m.last_rattler = b.get_vec<std::uint8_t>();
    m.prep_state = b.get<PackingState>();
  }
  if (format >= 4) m.ratchet.load(b, n);
  const auto nmeta = b.get<std::uint64_t>();
  if (nmeta > 1000) b.fail("implausible metadata");
  for (std::uint64_t k = 0; k < nmeta; ++k) {
    std::string key = b.get_str();
    const auto v = b.get<std::int64_t>();
    if (meta) (*meta)[key] = v;
  }
  if (b.pos() != data.size() - 8) b.fail("unexpected data after the end");

  // The checksum proves the bytes are the ones written; these checks that
  // they describe a state this code can continue (a hand-edited or crafted
  // file must not reach the physics half-consistent).
  auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  for (std::size_t i = 0; i < n; ++i)
    if (!(d.r[i] > 0) || !(d.inv_m[i] > 0) || !(d.inv_I[i] > 0) || !std::isfinite(d.r[i]) ||
        !std::isfinite(d.inv_m[i]) || !std::isfinite(d.inv_I[i]))
      b.fail("disk " + std::to_string(d.id[i]) + " has a non-positive radius, mass or inertia");
  using Doubles = const std::vector<double>*;
  for (Doubles v : std::initializer_list<Doubles>{&d.x, &d.y, &d.phi, &d.vx, &d.vy, &d.w, &blob})
    if (!finite(*v)) b.fail("the state holds a non-finite number");
  for (int k = 0; k < 2; ++k)
    if (!(w.walls.L[k] > 0) || !std::isfinite(w.walls.L[k]) || !std::isfinite(w.walls.v[k]) ||
        !(w.walls.mass[k] > 0) || !std::isfinite(w.walls.mass[k]) ||
        (m.prepared && (!(m.L0[k] > 0) || !std::isfinite(m.L0[k]))))
      b.fail("the walls' state is invalid");
  // Where a running state can be (check_world in run_checks.h stops a run
  // well inside this: a disk centre outside the box).
  const double span = 10.0 * std::max(w.walls.L[0], w.walls.L[1]);
  for (std::size_t i = 0; i < n; ++i)
    if (!(std::fabs(d.x[i]) < span && std::fabs(d.y[i]) < span))
      b.fail("disk " + std::to_string(d.id[i]) + " is outside the box");
  for (std::size_t k = 1; k < w.contacts.pairs.size(); ++k) {
    const Pair &p = w.contacts.pairs[k - 1], &q = w.contacts.pairs[k];
    if (p.i > q.i || (p.i == q.i && p.j >= q.j)) b.fail("the contact list is not sorted");
  }
  for (std::size_t i = 0; i < n && !never_built; ++i)
    for (int e = w.contacts.incident_start[i]; e < w.contacts.incident_start[i + 1]; ++e) {
      const Pair& p = w.contacts.pairs[static_cast<std::size_t>(w.contacts.incident[e])];
      if (p.i != static_cast<int>(i) && p.j != static_cast<int>(i)) b.fail("the contact index is inconsistent");
    }
  if (m.cycle < 0 || static_cast<std::size_t>(m.cycle) != m.records.size())
    b.fail("its cycle count does not match its cycle records");
  if (!m.prepared && (m.cycle != 0 || m.cycle_step != 0)) b.fail("an unprepared sample cannot be mid-loading");
  for (const auto* v : {&m.x_start, &m.y_start, &m.field_dx, &m.field_dy})
    if (!v->empty() && v->size() != n) b.fail("per-disk field arrays have the wrong length");
  for (const auto* v : {&m.cycle_rattler, &m.last_rattler})
    if (!v->empty() && v->size() != n) b.fail("per-disk rattler arrays have the wrong length");
  for (const auto& e : m.embedded)
    if (e.i < 0 || e.j <= e.i || e.j >= static_cast<int>(n))
      b.fail("an embedded contact names a disk that does not exist");

  m.density = s.scene_.particles.density;
  const std::vector<double> radii = input_radii(d);
  m.r_mean = std::accumulate(radii.begin(), radii.end(), 0.0) / static_cast<double>(n);
  s.scales_ = scales_for(s.scene_, radii);
  if (s.scales_.dt != dt) b.fail("its time step does not match its scene (written by another build?)");
  if (m.cycle_step < 0 || m.cycle_step >= s.scales_.steps_per_cycle)
    b.fail("its step within the cycle is outside the cycle");
  if (m.cycle_step > 0) {  // mid-cycle: the cycle's own records must be there
    if (m.samples.empty()) b.fail("a cycle in progress has no samples");
  }
  configure_world(w, s.scene_, s.scales_);
  w.ledger = m.prepared && s.scene_.output.energy;
  // Recreate the integrator without touching the state, then restore its own
  // (none for a sample saved before its preparation began).
  if (m.prepared || !blob.empty()) {
    w.start(kind, dt, /*prime=*/false);
    w.integrator().load(blob);
  }
  return s;
}

}  // namespace ratchet

// The cyclic loading of docs/model.md §7.3 (sigma2 = P0 (1 + Delta sigma (1 -
// cos 2 pi t / t0) / 2), sigma1 = P0) and the per-cycle measurements of §8:
// the samples within a cycle, the displacement fields and embedded points,
// the cycle's record at its end.
#include <algorithm>
#include <cmath>
#include <limits>

#include "simulation_impl.h"
#include "time_scales.h"

namespace ratchet {

void Simulation::begin_loading() {
  Impl& m = *impl_;
  World& w = m.world;
  const double p0 = scene_.loading.p0 * scene_.contact.k_n;
  // The reference box of the strains, and the cyclic phase's clock.
  w.drag = 0.0;
  w.ledger = scene_.output.energy;
  w.energy = {};
  w.clock.time = 0.0;
  w.clock.count_from(0);
  w.walls.sigma[0] = w.walls.sigma[1] = p0;
  w.start(scene_.integration.integrator, scales_.dt);
  m.L0[0] = w.walls.L[0];
  m.L0[1] = w.walls.L[1];
  m.prepared = true;
  m.cycle = 0;
  m.cycle_step = 0;
  m.prep_state = m.packing_state(scene_.analysis.rattler_contacts);
}

static void begin_cycle(Simulation::Impl& m, const Scene& sc) {
  World& w = m.world;
  m.samples.clear();
  const double p0 = sc.loading.p0 * sc.contact.k_n;
  m.samples.push_back({(m.wall_stress(1) - m.wall_stress(0)) / p0, m.eps(1) - m.eps(0), m.sliding_fraction()});
  m.cycle_rattler.assign(w.disks.size(), 0);
  m.fabric_peak = Fabric{};  // NaN until this cycle's peak measures it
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
    m.fabric_peak = m.fabric_now(scene_.analysis.rattler_contacts);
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
  rec.t = w.clock.time;
  analyse_cycle(in, rec);
  const PackingState st = m.packing_state(scene_.analysis.rattler_contacts);
  rec.phi = st.phi;
  rec.z = st.z;
  rec.z_nr = st.z_nr;
  rec.overlap_mean = st.overlap_mean;
  const Fabric end = m.fabric_now(scene_.analysis.rattler_contacts);
  rec.a_c_peak = m.fabric_peak.a_c;
  rec.a_n_peak = m.fabric_peak.a_n;
  rec.a_c_end = end.a_c;
  rec.a_n_end = end.a_n;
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

}  // namespace ratchet

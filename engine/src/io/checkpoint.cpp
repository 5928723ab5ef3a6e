// Checkpoints: written durably, read back whole or not at all.
#include "io/checkpoint.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <numeric>

#include "io/binary.h"
#include "ratchet/durable_file.h"
#include "ratchet/scene_io.h"
#include "simulation_impl.h"
#include "time_scales.h"

namespace ratchet {

namespace {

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
// And as format 4 stored it: up to contacts_in_cells.
struct CycleRecordFormat4 {
  double v[32];
};
static_assert(offsetof(CycleRecord, contacts_in_cells) + sizeof(double) == sizeof(CycleRecordFormat4));

// The header first: a file of another version is named as such, even when
// its layout (or its checksum) differs from ours. Leaves `b` after the
// version string; returns the format.
std::uint32_t read_header(BinaryReader& b, const std::string& data, const std::string& what) {
  if (data.size() < 8 + 4 + 8 + 8 || !std::equal(kMagic, kMagic + 8, data.data()))
    throw std::runtime_error(what + " is not a Ratchet checkpoint (or is truncated to " + std::to_string(data.size()) +
                             " bytes)");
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
  return format;
}

// The disks and their input ids; `scene` is the checkpoint's own (format 1
// sets its disk order).
void read_disks(BinaryReader& b, Disks& d, Scene& scene, std::uint32_t format) {
  for (auto* v : {&d.r, &d.inv_m, &d.inv_I, &d.x, &d.y, &d.phi, &d.vx, &d.vy, &d.w}) *v = b.get_vec<double>();
  const std::size_t n = d.r.size();
  for (auto* v : {&d.inv_m, &d.inv_I, &d.x, &d.y, &d.phi, &d.vx, &d.vy, &d.w})
    if (v->size() != n) b.fail("disk arrays of different lengths");
  if (n == 0 || static_cast<int>(n) != scene.particles.count) b.fail("disk count does not match its scene");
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
    scene.integration.disk_order = DiskOrder::input;
  }
  d.fx.assign(n, 0.0);
  d.fy.assign(n, 0.0);
  d.tq.assign(n, 0.0);
}

// The walls and the contact list with its tangential history. Returns
// whether the list was never built (a sample saved before its first step).
bool read_walls_and_contacts(BinaryReader& b, World& w) {
  const std::size_t n = w.disks.r.size();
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
  return never_built;
}

// The integrator as saved: its kind, step and own state (the Gear
// derivatives; empty before the preparation began).
struct SavedIntegrator {
  Integrator kind = Integrator::gear5;
  double dt = 0.0;
  std::vector<double> state;
};
SavedIntegrator read_integrator(BinaryReader& b) {
  SavedIntegrator s;
  s.kind = static_cast<Integrator>(b.get<std::int32_t>());
  if (s.kind != Integrator::gear5 && s.kind != Integrator::verlet) b.fail("unknown integrator");
  s.dt = b.get<double>();
  s.state = b.get_vec<double>();
  return s;
}

// The protocol's state: clocks, the loading's reference box, the cycle
// records and the cycle in progress with its records.
void read_protocol(BinaryReader& b, Simulation::Impl& m, std::uint32_t format) {
  World& w = m.world;
  w.drag = b.get<double>();
  w.energy = b.get<EnergyAccumulators>();
  w.clock.time = b.get<double>();
  w.steps = b.get<std::int64_t>();
  m.prepared = b.get<std::uint8_t>() != 0;
  m.L0[0] = b.get<double>();
  m.L0[1] = b.get<double>();
  m.cycle = b.get<int>();
  m.cycle_step = b.get<long long>();
  if (format >= 5) {
    m.records = b.get_vec<CycleRecord>();
  } else if (format == 4) {  // the records before the fabric columns
    for (const auto& old : b.get_vec<CycleRecordFormat4>()) {
      CycleRecord r;
      std::memcpy(static_cast<void*>(&r), &old, sizeof old);
      m.records.push_back(r);
    }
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
  if (format >= 5) m.fabric_peak = b.get<Fabric>();
  m.e_kin0 = b.get<double>();
  m.e_el0 = b.get<double>();
  m.acc0 = b.get<EnergyAccumulators>();
  m.x_start = b.get_vec<double>();
  m.y_start = b.get_vec<double>();
  m.field_dx = b.get_vec<double>();
  m.field_dy = b.get_vec<double>();
  m.embedded = b.get_vec<Simulation::Impl::Embedded>();
  m.contact_disp = b.get_vec<EmbeddedContactDisplacement>();
  if (format >= 3) {
    m.cycle_rattler = b.get_vec<std::uint8_t>();
    m.last_rattler = b.get_vec<std::uint8_t>();
    m.prep_state = b.get<PackingState>();
  }
}

// The ratchet-contact tracker (format 4 on; an older file starts it afresh
// at its next cycle, as a run that had none).
void read_ratchet_contacts(BinaryReader& b, Simulation::Impl& m, std::uint32_t format) {
  if (format >= 4) m.ratchet.load(b, m.world.disks.r.size());
}

void read_meta(BinaryReader& b, std::map<std::string, std::int64_t>* meta) {
  const auto nmeta = b.get<std::uint64_t>();
  if (nmeta > 1000) b.fail("implausible metadata");
  for (std::uint64_t k = 0; k < nmeta; ++k) {
    std::string key = b.get_str();
    const auto v = b.get<std::int64_t>();
    if (meta) (*meta)[key] = v;
  }
}

// The checksum proves the bytes are the ones written; these checks that
// they describe a state this code can continue (a hand-edited or crafted
// file must not reach the physics half-consistent).
void check_state(const BinaryReader& b, const Simulation::Impl& m, const std::vector<double>& integrator_state,
                 bool never_built) {
  const World& w = m.world;
  const Disks& d = w.disks;
  const std::size_t n = d.r.size();
  auto finite = [](const std::vector<double>& v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
  };
  for (std::size_t i = 0; i < n; ++i)
    if (!(d.r[i] > 0) || !(d.inv_m[i] > 0) || !(d.inv_I[i] > 0) || !std::isfinite(d.r[i]) ||
        !std::isfinite(d.inv_m[i]) || !std::isfinite(d.inv_I[i]))
      b.fail("disk " + std::to_string(d.id[i]) + " has a non-positive radius, mass or inertia");
  using Doubles = const std::vector<double>*;
  for (Doubles v : std::initializer_list<Doubles>{&d.x, &d.y, &d.phi, &d.vx, &d.vy, &d.w, &integrator_state})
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
}

}  // namespace

bool is_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char m[8] = {};
  f.read(m, 8);
  return f && std::equal(m, m + 8, kMagic);
}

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
  b.put(w.has_integrator() ? w.clock.dt : scales_.dt);
  // No integrator yet before the preparation starts: an empty state.
  b.put_vec(w.has_integrator() ? w.integrator().save() : std::vector<double>{});
  b.put(w.drag);
  b.put(w.energy);
  b.put(w.clock.time);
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
  b.put(m.fabric_peak);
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
  BinaryReader b(data, what);
  const std::uint32_t format = read_header(b, data, what);
  Simulation s;
  s.scene_ = parse_scene(b.get_str(), what);
  Impl& m = *s.impl_;
  World& w = m.world;
  read_disks(b, w.disks, s.scene_, format);
  const bool never_built = read_walls_and_contacts(b, w);
  const SavedIntegrator integrator = read_integrator(b);
  read_protocol(b, m, format);
  read_ratchet_contacts(b, m, format);
  read_meta(b, meta);
  if (b.pos() != data.size() - 8) b.fail("unexpected data after the end");
  check_state(b, m, integrator.state, never_built);

  // What the scene derives must be what was saved: the time step, and the
  // step within the cycle inside the cycle it gives.
  const std::size_t n = w.disks.r.size();
  m.density = s.scene_.particles.density;
  const std::vector<double> radii = input_radii(w.disks);
  m.r_mean = std::accumulate(radii.begin(), radii.end(), 0.0) / static_cast<double>(n);
  s.scales_ = scales_for(s.scene_, radii);
  if (s.scales_.dt != integrator.dt) b.fail("its time step does not match its scene (written by another build?)");
  if (m.cycle_step < 0 || m.cycle_step >= s.scales_.steps_per_cycle)
    b.fail("its step within the cycle is outside the cycle");
  if (m.cycle_step > 0) {  // mid-cycle: the cycle's own records must be there
    if (m.samples.empty()) b.fail("a cycle in progress has no samples");
  }
  configure_world(w, s.scene_, s.scales_);
  w.ledger = m.prepared && s.scene_.output.energy;
  // Recreate the integrator without touching the state, then restore its own
  // (none for a sample saved before its preparation began).
  if (m.prepared || !integrator.state.empty()) {
    w.start(integrator.kind, integrator.dt, /*prime=*/false);
    w.integrator().load(integrator.state);
  }
  if (m.prepared) m.count_loading_steps(s.scales_.steps_per_cycle);
  return s;
}

}  // namespace ratchet

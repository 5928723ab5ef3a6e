// The ratchet-contact tracker: docs/model.md §8.10.
#include "observe/ratchet_contacts.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "contact_law.h"
#include "io/binary.h"
#include "ratchet/snapshot.h"
#include "ratchet/vortex.h"

namespace ratchet {

namespace {

bool before(int i, int j, int a, int b) { return i < a || (i == a && j < b); }

}  // namespace

void RatchetTracker::remember(const Disks& d) {
  px_ = d.x;
  py_ = d.y;
  pphi_ = d.phi;
}

void RatchetTracker::begin_cycle(const Disks& d, const ContactList& c, const Law&) {
  now_.clear();
  for (const Pair& p : c.pairs) {
    if (!p.touching) continue;
    Entry e;
    e.i = p.i, e.j = p.j;
    e.xi0 = e.xi = p.xi;
    e.whole = 1;
    now_.push_back(e);
  }
  friction_other_ = 0.0;
  remember(d);
  active_ = true;
}

void RatchetTracker::sample(const Disks& d, const ContactList& c, const Law& law) {
  if (!active_) return;
  std::vector<Entry> next;
  next.reserve(now_.size() + 16);
  std::size_t a = 0;
  for (const Pair& p : c.pairs) {
    if (!p.touching) continue;
    while (a < now_.size() && before(now_[a].i, now_[a].j, p.i, p.j)) friction_other_ += now_[a++].work;
    if (a < now_.size() && now_[a].i == p.i && now_[a].j == p.j) {
      Entry e = now_[a++];
      const int i = p.i, j = p.j;
      // The relative tangential displacement of the two surfaces since the
      // last sample: the integral of the force loop's v_t (docs/model.md
      // §3.3-3.4) with the tangent of the interval's midpoint and the
      // branch lengths of its end.
      const double mx = 0.5 * (d.x[i] + px_[i] - d.x[j] - px_[j]), my = 0.5 * (d.y[i] + py_[i] - d.y[j] - py_[j]);
      const double md = std::hypot(mx, my);
      const double nx = md > 0 ? mx / md : 1.0, ny = md > 0 ? my / md : 0.0;
      const double tx = -ny, ty = nx;
      const double dist = std::hypot(d.x[i] - d.x[j], d.y[i] - d.y[j]);
      double bi, bj, s = 1.0;
      if (law.law == TangentialLaw::classic) {
        const Lens g = lens(d.r[i], d.r[j], dist);
        bi = g.a_i, bj = g.a_j;
      } else {
        bi = d.r[i], bj = d.r[j];
        const double rs = d.r[i] + d.r[j];
        if (dist > std::fabs(d.r[i] - d.r[j]) && dist > 0) s = std::min(rs / dist, 2.0);
      }
      const double drx = (d.x[i] - px_[i]) - (d.x[j] - px_[j]), dry = (d.y[i] - py_[i]) - (d.y[j] - py_[j]);
      const double du = s * (drx * tx + dry * ty) - bi * (d.phi[i] - pphi_[i]) - bj * (d.phi[j] - pphi_[j]);
      // What of it the spring did not take slid, against the Coulomb force
      // k_t |xi| (the spring's mean over the interval).
      const double slid = du - (p.xi - e.xi);
      e.work += law.k_t * 0.5 * (std::fabs(e.xi) + std::fabs(p.xi)) * std::fabs(slid);
      e.u += du;
      e.xi = p.xi;
      next.push_back(e);
    } else {
      Entry e;
      e.i = p.i, e.j = p.j;
      e.xi0 = e.xi = p.xi;
      next.push_back(e);
    }
  }
  for (; a < now_.size(); ++a) friction_other_ += now_[a].work;
  now_ = std::move(next);
  remember(d);
}

RatchetStats RatchetTracker::end_cycle(const Disks& d, double slip_min, int K) {
  RatchetStats st;
  last_.clear();
  if (!active_) {  // a cycle begun without the tracker (resumed from an older checkpoint)
    runs_.clear();
    return st;
  }
  std::vector<Run> runs;
  double total = friction_other_, ratchet_work = 0.0;
  long long age_sum = 0;
  std::size_t a = 0;
  for (const Entry& e : now_) {
    total += e.work;
    if (!e.whole) continue;
    const double slip = e.u - (e.xi - e.xi0);
    if (!(std::fabs(slip) > slip_min)) continue;
    const int dir = slip > 0 ? 1 : -1;
    while (a < runs_.size() && before(runs_[a].i, runs_[a].j, e.i, e.j)) ++a;
    const bool same = a < runs_.size() && runs_[a].i == e.i && runs_[a].j == e.j && runs_[a].dir == dir;
    Run r{e.i, e.j, dir, same ? runs_[a].age + 1 : 1};
    runs.push_back(r);
    // Outside in input ids i < j with the normal from j to i: swapping the
    // ends flips n and t, and the slip along t keeps its sign.
    const bool flip = d.id[e.i] > d.id[e.j];
    const int p = flip ? e.j : e.i, q = flip ? e.i : e.j;
    const double dx = d.x[p] - d.x[q], dy = d.y[p] - d.y[q];
    const double dist = std::hypot(dx, dy);
    const Lens g = lens(d.r[p], d.r[q], dist);
    RatchetContact rc;
    rc.i = d.id[p];
    rc.j = d.id[q];
    rc.nx = dist > 0 ? dx / dist : 1.0;
    rc.ny = dist > 0 ? dy / dist : 0.0;
    rc.cx = d.x[p] - g.a_i * rc.nx;
    rc.cy = d.y[p] - g.a_i * rc.ny;
    rc.slip = slip;
    rc.dissipation = e.work;
    rc.age = r.age;
    last_.push_back(rc);
    if (r.age >= K) {
      ++st.count;
      ratchet_work += e.work;
      age_sum += r.age;
    }
  }
  std::sort(last_.begin(), last_.end(),
            [](const RatchetContact& x, const RatchetContact& y) { return before(x.i, x.j, y.i, y.j); });
  runs_ = std::move(runs);
  st.friction_estimate = total;
  st.dissipation_share = total > 0 ? ratchet_work / total : 0.0;
  st.mean_age = st.count ? static_cast<double>(age_sum) / st.count : 0.0;
  active_ = false;
  now_.clear();
  friction_other_ = 0.0;
  return st;
}

void RatchetTracker::save(BinaryWriter& b) const {
  b.put(static_cast<std::uint8_t>(active_));
  b.put(friction_other_);
  b.put_vec(now_);
  b.put_vec(px_);
  b.put_vec(py_);
  b.put_vec(pphi_);
  b.put_vec(runs_);
  b.put<std::uint64_t>(last_.size());
  for (const RatchetContact& c : last_) {  // field by field: the struct has padding
    b.put(c.i), b.put(c.j), b.put(c.cx), b.put(c.cy), b.put(c.nx), b.put(c.ny), b.put(c.slip);
    b.put(c.dissipation), b.put(c.age);
  }
}

void RatchetTracker::load(BinaryReader& b, std::size_t disks) {
  active_ = b.get<std::uint8_t>() != 0;
  friction_other_ = b.get<double>();
  now_ = b.get_vec<Entry>();
  px_ = b.get_vec<double>();
  py_ = b.get_vec<double>();
  pphi_ = b.get_vec<double>();
  runs_ = b.get_vec<Run>();
  const auto n = b.get<std::uint64_t>();
  if (n > (1u << 26)) b.fail("implausible ratchet-contact count");
  // Entry by entry: a crafted count runs out of data before it allocates much.
  last_.clear();
  last_.reserve(std::min<std::uint64_t>(n, 1u << 12));
  for (std::uint64_t k = 0; k < n; ++k) {
    RatchetContact c;
    c.i = b.get<int>(), c.j = b.get<int>(), c.cx = b.get<double>(), c.cy = b.get<double>();
    c.nx = b.get<double>(), c.ny = b.get<double>(), c.slip = b.get<double>();
    c.dissipation = b.get<double>(), c.age = b.get<int>();
    last_.push_back(c);
  }
  const int nd = static_cast<int>(disks);
  for (const auto* v : {&px_, &py_, &pphi_})
    if (active_ && v->size() != disks) b.fail("the ratchet tracker's disk arrays have the wrong length");
  auto bad = [nd](int i, int j) { return i < 0 || j <= i || j >= nd; };
  for (const Entry& e : now_)
    if (bad(e.i, e.j)) b.fail("a tracked contact names a disk that does not exist");
  for (const Run& r : runs_)
    if (bad(r.i, r.j) || (r.dir != 1 && r.dir != -1) || r.age < 1) b.fail("a ratchet run is invalid");
  for (const RatchetContact& c : last_)
    if (c.i < 0 || c.j < 0 || c.i >= nd || c.j >= nd || c.i == c.j) b.fail("a ratchet contact names a disk that does not exist");
}

double fraction_at_cells(const VortexCells& cells, const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || cells.nx <= 0 || cells.ny <= 0 || cells.label.size() != static_cast<std::size_t>(cells.nx) * cells.ny)
    return std::numeric_limits<double>::quiet_NaN();
  std::size_t at = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const int i = std::clamp(static_cast<int>(std::floor(x[k] / cells.hx)), 0, cells.nx - 1);
    const int j = std::clamp(static_cast<int>(std::floor(y[k] / cells.hy)), 0, cells.ny - 1);
    bool hit = false;
    for (int b = std::max(0, j - 1); b <= std::min(cells.ny - 1, j + 1) && !hit; ++b)
      for (int a = std::max(0, i - 1); a <= std::min(cells.nx - 1, i + 1) && !hit; ++a)
        hit = cells.label[static_cast<std::size_t>(b) * cells.nx + a] >= 0;
    at += hit;
  }
  return static_cast<double>(at) / static_cast<double>(x.size());
}

void ratchet_at_cells(const Snapshot& s, const Disks& d, const ContactList& c, const std::vector<RatchetContact>& last,
                      int K, double& ratchet_fraction, double& contacts_fraction) {
  const VortexCells cells = find_vortex_cells(s.x, s.y, s.dx, s.dy, s.box_w, s.box_h, VortexParams{}, s.rattler);
  std::vector<double> x, y;
  for (const RatchetContact& r : last)
    if (r.age >= K) x.push_back(r.cx), y.push_back(r.cy);
  ratchet_fraction = fraction_at_cells(cells, x, y);
  x.clear(), y.clear();
  for (const Pair& p : c.pairs) {
    if (!p.touching) continue;
    const double dx = d.x[p.i] - d.x[p.j], dy = d.y[p.i] - d.y[p.j];
    const double dist = std::hypot(dx, dy);
    const double a = lens(d.r[p.i], d.r[p.j], dist).a_i;
    x.push_back(d.x[p.i] - (dist > 0 ? a * dx / dist : a));
    y.push_back(d.y[p.i] - (dist > 0 ? a * dy / dist : 0.0));
  }
  contacts_fraction = fraction_at_cells(cells, x, y);
}

}  // namespace ratchet

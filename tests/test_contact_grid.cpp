// The contact search's cell grid stays bounded when a disk escapes far from
// the box (a run about to fail its state check, or a fuzzed checkpoint), and
// the pairs it finds are still every pair within the skin.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "contacts.h"

using namespace ratchet;

namespace {
std::set<std::pair<int, int>> brute_force(const Disks& d, double skin) {
  std::set<std::pair<int, int>> out;
  for (int i = 0; i < static_cast<int>(d.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(d.size()); ++j)
      if (std::hypot(d.x[i] - d.x[j], d.y[i] - d.y[j]) < d.r[i] + d.r[j] + skin) out.insert({i, j});
  return out;
}

// n disks of radius 0.02-0.03 at random in the unit square (overlaps allowed).
Disks random_disks(int n, std::mt19937_64& rng) {
  Disks d;
  d.resize(n);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    d.r[i] = 0.02 + 0.01 * u(rng);
    d.x[i] = u(rng);
    d.y[i] = u(rng);
  }
  return d;
}
}  // namespace

TEST(ContactGrid, EscapedDiskKeepsTheGridSmallAndThePairsRight) {
  const int n = 200;
  std::mt19937_64 rng(3);
  Disks d = random_disks(n, rng);
  // Two disks far away, one of them next to a third, so the far cell must still find its pair.
  d.x[0] = 1e7;
  d.y[0] = 3e6;
  d.x[1] = 1e7 + 0.03;
  d.y[1] = 3e6;
  Walls w;
  w.L[0] = w.L[1] = 1.0;
  ContactList c;
  c.set_skin(0.01);
  c.rebuild(d, w);
  EXPECT_LE(c.grid_cells(), static_cast<std::size_t>(16 * n + 4096));
  std::set<std::pair<int, int>> found;
  for (const Pair& p : c.pairs) found.insert({std::min(p.i, p.j), std::max(p.i, p.j)});
  const auto want = brute_force(d, 0.01);
  EXPECT_TRUE(want.count({0, 1}));
  for (const auto& p : want) EXPECT_TRUE(found.count(p)) << p.first << "-" << p.second;
}

// The rebuild in parts (World::step_parallel shares the rows among threads)
// makes the serial rebuild's list: the same pairs in the same order, each
// with the history it had, the same wall contacts and incidence lists, for
// part counts that do and do not divide N, and more parts than disks.
TEST(ContactGrid, RebuildInPartsIsTheSerialRebuild) {
  const int n = 301;
  std::mt19937_64 rng(7);
  Disks d = random_disks(n, rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Walls w;
  w.L[0] = w.L[1] = 1.0;
  ContactList first;
  first.set_skin(0.01);
  first.rebuild(d, w);
  // A history to carry: every pair marked by its place in the first list.
  for (std::size_t k = 0; k < first.pairs.size(); ++k) first.pairs[k].xi = static_cast<double>(k + 1);
  for (std::size_t k = 0; k < first.walls.size(); ++k) first.walls[k].xi = -static_cast<double>(k + 1);
  for (int i = 0; i < n; ++i) {  // the disks move, so pairs come and go
    d.x[i] += 0.01 * (u(rng) - 0.5);
    d.y[i] += 0.01 * (u(rng) - 0.5);
  }
  ContactList serial = first;
  serial.rebuild(d, w);
  int carried = 0;
  for (const Pair& p : serial.pairs) carried += p.xi != 0.0;
  ASSERT_GT(carried, 0);
  ASSERT_LT(carried, static_cast<int>(serial.pairs.size()));  // some pairs are new
  for (int parts : {1, 2, 3, 7, 400}) {
    ContactList c = first;
    c.rebuild_begin(d, w, parts);
    for (int t = parts - 1; t >= 0; --t) c.rebuild_rows(d, t);  // any order, as threads would
    c.rebuild_end(d, w);
    ASSERT_EQ(c.pairs.size(), serial.pairs.size()) << parts;
    for (std::size_t k = 0; k < c.pairs.size(); ++k) {
      EXPECT_EQ(c.pairs[k].i, serial.pairs[k].i) << parts << " " << k;
      EXPECT_EQ(c.pairs[k].j, serial.pairs[k].j) << parts << " " << k;
      EXPECT_EQ(c.pairs[k].xi, serial.pairs[k].xi) << parts << " " << k;
    }
    ASSERT_EQ(c.walls.size(), serial.walls.size());
    for (std::size_t k = 0; k < c.walls.size(); ++k) EXPECT_EQ(c.walls[k].xi, serial.walls[k].xi);
    EXPECT_EQ(c.incident_start, serial.incident_start);
    EXPECT_EQ(c.incident, serial.incident);
    EXPECT_EQ(c.builds, serial.builds);
  }
}

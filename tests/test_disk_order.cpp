// integration.disk_order: the engine keeps the disks in Morton order
// internally (spatial, the default) or in the packing's order (input), and
// everything it shows outside is in input order either way: snapshots,
// contacts, contact displacements, failure messages, checkpoints that resume
// bit for bit, and checkpoints of format 1 (written in input order) still load.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <unistd.h>

#include "io/binary.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"

using namespace ratchet;
namespace fs = std::filesystem;

namespace {

const std::string kPacking = std::string(RATCHET_SOURCE_DIR) + "/assets/packings/n1000_s1.xyr";
const std::string kSmallPacking = std::string(RATCHET_SOURCE_DIR) + "/assets/packings/n400.xyr";

Scene packing_scene(const std::string& packing, int count, DiskOrder order) {
  Scene s;
  s.name = "disk_order";
  s.particles.packing = packing;
  s.particles.count = count;
  s.integration.integrator = Integrator::verlet;
  s.integration.disk_order = order;
  s.loading.t0 = 50;
  s.analysis.samples_per_cycle = 20;
  s.output.series_per_cycle = 10;
  return s;
}

bool is_identity(const std::vector<int>& ids) {
  for (std::size_t k = 0; k < ids.size(); ++k)
    if (ids[k] != static_cast<int>(k)) return false;
  return true;
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "/ratchet_disk_order_" + std::to_string(::getpid()) + "_" + name;
}

// Mean distance between the centres of consecutive disks of `order`.
double mean_step(const PackingFile& f, const std::vector<int>& order) {
  double s = 0.0;
  for (std::size_t k = 1; k < order.size(); ++k)
    s += std::hypot(f.x[order[k]] - f.x[order[k - 1]], f.y[order[k]] - f.y[order[k - 1]]);
  return s / static_cast<double>(order.size() - 1);
}

void expect_same_snapshot(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.r, b.r);
  EXPECT_EQ(a.phi, b.phi);
  EXPECT_EQ(a.vx, b.vx);
  EXPECT_EQ(a.vy, b.vy);
  EXPECT_EQ(a.omega, b.omega);
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.dx, b.dx);
  EXPECT_EQ(a.dy, b.dy);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    EXPECT_EQ(a.contacts[c].i, b.contacts[c].i);
    EXPECT_EQ(a.contacts[c].j, b.contacts[c].j);
    EXPECT_EQ(a.contacts[c].fn, b.contacts[c].fn);
    EXPECT_EQ(a.contacts[c].ft, b.contacts[c].ft);
  }
  ASSERT_EQ(a.embedded.size(), b.embedded.size());
  for (std::size_t c = 0; c < a.embedded.size(); ++c) {
    EXPECT_EQ(a.embedded[c].i, b.embedded[c].i);
    EXPECT_EQ(a.embedded[c].six, b.embedded[c].six);
    EXPECT_EQ(a.embedded[c].sjy, b.embedded[c].sjy);
  }
}

}  // namespace

TEST(DiskOrder, SceneKeyParsesEmitsAndNamesTheAllowedValues) {
  EXPECT_EQ(Scene{}.integration.disk_order, DiskOrder::spatial);
  Scene s;
  apply_override(s, "integration.disk_order=input");
  EXPECT_EQ(s.integration.disk_order, DiskOrder::input);
  EXPECT_NE(scene_to_json(s).find("\"disk_order\": \"input\""), std::string::npos);
  EXPECT_EQ(parse_scene(scene_to_json(s)).integration.disk_order, DiskOrder::input);
  try {
    apply_override(s, "integration.disk_order=morton");
    FAIL() << "an unknown disk_order was accepted";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("integration.disk_order"), std::string::npos) << msg;
    EXPECT_NE(msg.find("\"spatial\", \"input\""), std::string::npos) << msg;
  }
  EXPECT_EQ(s.integration.disk_order, DiskOrder::input);  // untouched on error
}

// (a) The snapshot of a freshly made sample is the packing file, bit for bit
// and in file order; its contacts name file disks.
TEST(DiskOrder, SpatialSnapshotIsTheFileInFileOrder) {
  const PackingFile f = read_packing(kPacking);
  Simulation sim(packing_scene(kPacking, 1000, DiskOrder::spatial));
  ASSERT_FALSE(is_identity(sim.disk_ids()));  // the order really changed
  const Snapshot s = sim.snapshot(true);
  EXPECT_EQ(s.x, f.x);
  EXPECT_EQ(s.y, f.y);
  EXPECT_EQ(s.r, f.r);
  EXPECT_EQ(s.box_w, f.box_w);
  EXPECT_EQ(s.box_h, f.box_h);

  // One step: the packing is at rest, so the disks move by far less than
  // the tolerances below; a wrong id would put a contact's ends ~0.3 m apart.
  Simulation ref(packing_scene(kPacking, 1000, DiskOrder::input));
  sim.skip_preparation();
  ref.skip_preparation();
  sim.step();
  ref.step();
  const Snapshot a = sim.snapshot(true), b = ref.snapshot(true);
  // How far that step moved the disks bounds how far the contacts' geometry
  // can be from the file's.
  double moved = 0.0;
  for (std::size_t i = 0; i < f.r.size(); ++i) moved = std::max(moved, std::hypot(a.x[i] - f.x[i], a.y[i] - f.y[i]));
  ASSERT_LT(moved, 1e-4 * f.r[0]);
  EXPECT_EQ(a.z, b.z);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  ASSERT_GT(a.contacts.size(), 1500u);
  std::size_t disk_contacts = 0;
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    const SnapshotContact &p = a.contacts[c], &q = b.contacts[c];
    ASSERT_EQ(p.i, q.i) << c;
    ASSERT_EQ(p.j, q.j) << c;
    EXPECT_NEAR(p.fn, q.fn, 1e-9 * std::fabs(q.fn) + 1e-12) << c;
    EXPECT_NEAR(p.nx, q.nx, 1e-12) << c;
    EXPECT_NEAR(p.cx, q.cx, 1e-12) << c;
    EXPECT_EQ(p.sliding, q.sliding) << c;
    if (p.j < 0) continue;
    ++disk_contacts;
    ASSERT_LT(p.i, p.j);
    // The file's coordinates of the two ends: touching, normal from j to i.
    const double dx = f.x[p.i] - f.x[p.j], dy = f.y[p.i] - f.y[p.j], d = std::hypot(dx, dy);
    EXPECT_LT(d, f.r[p.i] + f.r[p.j] + 2.0 * moved) << p.i << " " << p.j;
    EXPECT_GT(d, std::max(f.r[p.i], f.r[p.j])) << p.i << " " << p.j;
    EXPECT_NEAR(p.nx, dx / d, 2.0 * moved / d + 1e-12);
    EXPECT_NEAR(p.ny, dy / d, 2.0 * moved / d + 1e-12);
    // The contact point lies between the centres, on the line joining them.
    const double t = ((p.cx - f.x[p.j]) * dx + (p.cy - f.y[p.j]) * dy) / (d * d);
    EXPECT_GT(t, 0.0);
    EXPECT_LT(t, 1.0);
  }
  EXPECT_GT(disk_contacts, 1500u);
}

// (b) Consecutive internal disks are neighbours in space. n1000_s1.xyr is in
// random order (mean step 0.319 m, about the mean distance of two random
// points of its 0.62 m box, 0.52 L = 0.32 m); in Morton order the mean step
// is 0.0321 m, 1.6 mean diameters: ratio 0.1007 (computed with numpy from the
// same key, 2^16 cells per side of the larger box edge).
TEST(DiskOrder, InternalOrderIsSpatial) {
  const PackingFile f = read_packing(kPacking);
  Simulation sim(packing_scene(kPacking, 1000, DiskOrder::spatial));
  const std::vector<int>& ids = sim.disk_ids();
  std::vector<int> input(ids.size());
  std::iota(input.begin(), input.end(), 0);
  std::vector<int> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, input);  // a permutation
  const double in = mean_step(f, input), sp = mean_step(f, ids);
  EXPECT_NEAR(in, 0.3191, 0.0005);
  EXPECT_NEAR(sp / in, 0.1007, 0.0005);
}

// (c) disk_order = input keeps the file's order.
TEST(DiskOrder, InputOrderIsTheIdentity) {
  Simulation sim(packing_scene(kPacking, 1000, DiskOrder::input));
  EXPECT_TRUE(is_identity(sim.disk_ids()));
  EXPECT_EQ(sim.disk_ids().size(), 1000u);
}

TEST(DiskOrder, IsNotALiveParameter) {
  Scene s = packing_scene(kSmallPacking, 400, DiskOrder::spatial);
  Simulation sim(s);
  s.integration.disk_order = DiskOrder::input;
  try {
    sim.update_scene(s);
    FAIL() << "a live change of disk_order was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("disk_order"), std::string::npos) << e.what();
  }
  EXPECT_EQ(sim.scene().integration.disk_order, DiskOrder::spatial);
}

// The per-cycle records in input ids: a run in spatial order and one in input
// order list the same contacts with the same displacements (up to the
// rounding-level difference of their trajectories: the forces on a disk are
// summed in another order).
TEST(DiskOrder, ContactDisplacementsAndFieldsAreInInputOrder) {
  Scene s = packing_scene(kSmallPacking, 400, DiskOrder::spatial);
  s.output.fields = true;
  s.output.contact_displacements = true;
  Simulation a(s);
  s.integration.disk_order = DiskOrder::input;
  Simulation b(s);
  ASSERT_FALSE(is_identity(a.disk_ids()));
  // Two cycles: the first starts from a primed state without touching
  // flags, so only the second records contacts.
  for (Simulation* sim : {&a, &b}) {
    sim->skip_preparation();
    sim->run_cycle();
    sim->run_cycle();
  }
  const auto &ea = a.contact_displacements(), &eb = b.contact_displacements();
  ASSERT_GT(ea.size(), 500u);
  ASSERT_EQ(ea.size(), eb.size());
  double smax = 0.0;
  for (const auto& e : eb) smax = std::max({smax, std::fabs(e.six), std::fabs(e.sjx), std::fabs(e.siy)});
  ASSERT_GT(smax, 0.0);
  for (std::size_t c = 0; c < ea.size(); ++c) {
    ASSERT_EQ(ea[c].i, eb[c].i) << c;
    ASSERT_EQ(ea[c].j, eb[c].j) << c;
    EXPECT_NEAR(ea[c].cx, eb[c].cx, 1e-12) << c;
    EXPECT_NEAR(ea[c].six, eb[c].six, 1e-6 * smax) << c;
    EXPECT_NEAR(ea[c].siy, eb[c].siy, 1e-6 * smax) << c;
    EXPECT_NEAR(ea[c].sjx, eb[c].sjx, 1e-6 * smax) << c;
    EXPECT_NEAR(ea[c].sjy, eb[c].sjy, 1e-6 * smax) << c;
  }
  const Snapshot sa = a.snapshot(false), sb = b.snapshot(false);
  ASSERT_EQ(sa.dx.size(), 400u);
  double dmax = 0.0;
  for (double v : sb.dx) dmax = std::max(dmax, std::fabs(v));
  ASSERT_GT(dmax, 0.0);
  for (std::size_t i = 0; i < 400; ++i) {
    EXPECT_NEAR(sa.dx[i], sb.dx[i], 1e-6 * dmax) << i;
    EXPECT_NEAR(sa.x[i], sb.x[i], 1e-9) << i;
    EXPECT_EQ(sa.r[i], sb.r[i]) << i;
  }
}

// (d) A checkpoint holds the internal order: a resumed run is the run
// continued in one go, bit for bit, and keeps its order.
TEST(DiskOrder, CheckpointResumesBitExactInSpatialOrder) {
  Scene s = packing_scene(kSmallPacking, 400, DiskOrder::spatial);
  s.output.fields = true;
  s.output.contact_displacements = true;
  Simulation sim(s);
  sim.skip_preparation();
  sim.run_cycle();
  for (int k = 0; k < 57; ++k) sim.step();  // mid-cycle, with a completed cycle's records
  const std::string path = temp_path("resume.ckpt");
  sim.save_checkpoint(path);
  Simulation back = Simulation::load_checkpoint(path);
  fs::remove(path);
  EXPECT_EQ(back.disk_ids(), sim.disk_ids());
  EXPECT_EQ(back.scene().integration.disk_order, DiskOrder::spatial);
  EXPECT_EQ(back.state_hash(), sim.state_hash());
  expect_same_snapshot(back.snapshot(true), sim.snapshot(true));
  sim.run_cycle();
  back.run_cycle();
  for (int k = 0; k < 31; ++k) sim.step(), back.step();
  EXPECT_EQ(back.state_hash(), sim.state_hash());
  expect_same_snapshot(back.snapshot(true), sim.snapshot(true));
  ASSERT_EQ(back.cycles().size(), 2u);
  EXPECT_EQ(back.cycles().back().gamma_p, sim.cycles().back().gamma_p);
}

// (d) A checkpoint of format 1 (before disk_order; in input order) loads,
// says so in its scene, resumes, and re-saved (format 2) resumes identically.
// Two of them: the image tests' input (format 1 until scripts/regen_goldens.sh
// --input rewrites it) and the fuzz seed kept for that format.
TEST(DiskOrder, FormatOneCheckpointLoadsInInputOrder) {
  const std::string root = RATCHET_SOURCE_DIR;
  int checked = 0;
  for (const std::string& file : {root + "/assets/golden/input/checkpoint.bin",
                                 root + "/fuzz/corpus/checkpoint/format1_one_cycle"}) {
    SCOPED_TRACE(file);
    std::ifstream f(file, std::ios::binary);
    std::stringstream text;
    text << f.rdbuf();
    std::string bytes = text.str();
    ASSERT_GT(bytes.size(), 12u);
    std::uint32_t format;
    std::memcpy(&format, bytes.data() + 8, 4);
    if (file.find("/fuzz/") != std::string::npos) {  // a seed: without its checksum
      const std::uint64_t sum = fnv1a(bytes.data(), bytes.size());
      bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
    } else if (format != 1) {
      continue;  // the goldens were regenerated: the seed still covers format 1
    }
    ASSERT_EQ(format, 1u);
    ++checked;
    Simulation old = Simulation::load_checkpoint_data(bytes, file);
    EXPECT_TRUE(is_identity(old.disk_ids()));
    EXPECT_EQ(old.scene().integration.disk_order, DiskOrder::input);
    const std::string path = temp_path("resaved.ckpt");
    old.save_checkpoint(path);
    Simulation again = Simulation::load_checkpoint(path);
    fs::remove(path);
    EXPECT_EQ(again.state_hash(), old.state_hash());
    for (int k = 0; k < 40; ++k) old.step(), again.step();
    EXPECT_EQ(again.state_hash(), old.state_hash());
    EXPECT_EQ(again.scene().integration.disk_order, DiskOrder::input);
    expect_same_snapshot(again.snapshot(true), old.snapshot(true));
  }
  EXPECT_GE(checked, 1);
}

// (e) A run that fails names the disk by its input index, not its internal one.
TEST(DiskOrder, FailureNamesTheInputIndex) {
  const PackingFile f = read_packing(kPacking);
  const int a = 500;  // pushed half a radius through the right wall
  std::ostringstream text;
  text.precision(17);
  text << "box " << f.box_w << " " << f.box_h << "\n";
  for (std::size_t i = 0; i < f.r.size(); ++i)
    text << (static_cast<int>(i) == a ? f.box_w + 0.5 * f.r[i] : f.x[i]) << " " << f.y[i] << " " << f.r[i] << "\n";
  const std::string path = temp_path("through_wall.xyr");
  std::ofstream(path) << text.str();
  Simulation sim(packing_scene(path, 1000, DiskOrder::spatial));
  fs::remove(path);
  const std::vector<int>& ids = sim.disk_ids();
  const auto internal = static_cast<int>(std::find(ids.begin(), ids.end(), a) - ids.begin());
  ASSERT_NE(internal, a);  // else the test could not tell the two apart
  try {
    sim.prepare();
    FAIL() << "a disk outside the box went unnoticed";
  } catch (const RunError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("disk " + std::to_string(a) + " (radius"), std::string::npos) << msg;
    EXPECT_NE(msg.find("right wall"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("disk " + std::to_string(internal) + " "), std::string::npos) << msg;
  }
}

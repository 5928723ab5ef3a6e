// `ratchet run ... --snapshot-every K` as a user runs it (no display): the
// frames are there, of the right size, not blank, the same pictures as
// `ratchet snapshot` draws of the same state, continued by a resume; a run
// that cannot draw its frames fails before it starts. Also: a reused
// OffscreenRenderer draws what a fresh one draws.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "fixture.h"

namespace fs = std::filesystem;

namespace ratchet::test {
namespace {

struct Result {
  int status = -1;
  std::string output;
};

Result sh(const std::string& cmd) {
  Result r;
  std::FILE* p = popen(("env -u DISPLAY " + cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}
// Quoted for the shell (built with append: operator+ on a literal trips a false -Wrestrict of GCC 12).
std::string q(const fs::path& p) {
  std::string s = "'";
  s.append(p.string()).append("'");
  return s;
}
Result ratchet(const std::string& args) { return sh(std::string("'") + RATCHET_CLI + "' " + args); }
Result snapshot(const std::string& args) { return sh(std::string("'") + RATCHET_SNAPSHOT_CLI + "' " + args); }

// A per-test directory (ctest runs the tests of this program in parallel).
fs::path temp_dir() {
  const fs::path d = fs::path(::testing::TempDir()) /
                     (std::string("ratchet_frames_") + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string tiny_scene(const fs::path& dir, const std::string& extra = "") {
  const fs::path p = dir / "tiny.json";
  std::ofstream(p) << R"({"name": "tiny", "particles": {"count": 60}, "loading": {"t0": 300, "cycles": 2},
    "analysis": {"samples_per_cycle": 60}, "output": {"series_per_cycle": 20)"
                   << extra << "}}";
  return q(p);
}

// Not blank: many colours, and not all of the picture one colour (a plot
// alone is mostly background: max_same 0.97 for it).
void expect_not_blank(const Image& im, const std::string& what, double max_same = 0.9) {
  std::set<std::uint32_t> colours;
  std::size_t same = 0;
  const std::uint8_t* first = im.at(0, 0);
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const std::uint8_t* p = im.at(x, y);
      colours.insert(std::uint32_t(p[0]) << 16 | std::uint32_t(p[1]) << 8 | p[2]);
      same += p[0] == first[0] && p[1] == first[1] && p[2] == first[2];
    }
  EXPECT_GT(colours.size(), 100u) << what;
  EXPECT_LT(static_cast<double>(same) / (static_cast<double>(im.w) * im.h), max_same) << what;
}

TEST(RunFrames, EveryCycleWritesADashboardFrame) {
  const fs::path d = temp_dir();
  const Result r = ratchet("run " + tiny_scene(d) + " --out '" + (d / "run").string() + "' --snapshot-every 1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 frame(s) in"), std::string::npos) << r.output;
  Image frame[2];
  for (int c = 1; c <= 2; ++c) {
    const fs::path f = d / "run" / "frames" / ("dashboard_00000" + std::to_string(c) + ".png");
    ASSERT_TRUE(fs::exists(f)) << f << "\n" << r.output;
    frame[c - 1] = read_png(f.string());
    EXPECT_EQ(frame[c - 1].w, 1024) << f;  // the default size, as for ratchet snapshot
    EXPECT_EQ(frame[c - 1].h, 1024) << f;
    expect_not_blank(frame[c - 1], f.string());
  }
  EXPECT_FALSE(compare(frame[0], frame[1], 0).exact()) << "the two cycles' frames are the same picture";
  EXPECT_FALSE(fs::exists(d / "run" / "frames" / "dashboard_000001.png.tmp"));

  // The same renderer as `ratchet snapshot`: the last frame is its picture of
  // the run directory (checkpoint at exit plus series.csv).
  const std::string snap = (d / "snap.png").string();
  const Result s = snapshot(q(d / "run") + " --view dashboard --out " + q(snap) + " --quiet");
  ASSERT_EQ(s.status, 0) << s.output;
  const Diff diff = compare(frame[1], read_png(snap), kThreshold);
  EXPECT_TRUE(within_tolerance(diff)) << "max " << diff.max << " mean " << diff.mean << " over " << diff.over;
}

TEST(RunFrames, ViewSizeAndResume) {
  const fs::path d = temp_dir();
  const std::string scene = tiny_scene(d);
  const std::string dir = (d / "run").string();
  Result r = ratchet("run " + scene + " --quiet --cycles 1 --out '" + dir +
                     "' --snapshot-every 1 --snapshot-view loop --snapshot-size 320x240");
  ASSERT_EQ(r.status, 0) << r.output;
  r = ratchet("resume '" + dir + "' --quiet --cycles 1 --snapshot-every 1 --snapshot-view loop --snapshot-size 320x240");
  ASSERT_EQ(r.status, 0) << r.output;
  // An uninterrupted run for comparison: the resumed frame has the history of cycle 1 too.
  const std::string full = (d / "full").string();
  r = ratchet("run " + scene + " --quiet --out '" + full + "' --snapshot-every 2 --snapshot-view loop --snapshot-size 320x240");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(full + "/frames/loop_000001.png"));  // every 2 cycles
  const Image a = read_png(dir + "/frames/loop_000002.png"), b = read_png(full + "/frames/loop_000002.png");
  ASSERT_EQ(a.w, 320);
  ASSERT_EQ(a.h, 240);
  expect_not_blank(a, "loop_000002.png", 0.97);
  EXPECT_TRUE(compare(a, b, 0).exact()) << "the resumed run's frame differs from the uninterrupted run's";
  EXPECT_TRUE(fs::exists(dir + "/frames/loop_000001.png"));
}

TEST(RunFrames, ForceRemovesStaleFramesOnly) {
  const fs::path d = temp_dir();
  const std::string dir = (d / "run").string();
  fs::create_directories(dir + "/frames");
  std::ofstream(dir + "/frames/dashboard_000009.png") << "stale";
  std::ofstream(dir + "/frames/notes.txt") << "mine";
  const Result r = ratchet("run " + tiny_scene(d) + " --quiet --cycles 1 --force --out '" + dir +
                           "' --snapshot-every 1 --snapshot-view disks --snapshot-size 64");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir + "/frames/dashboard_000009.png"));
  EXPECT_TRUE(fs::exists(dir + "/frames/notes.txt"));
  EXPECT_TRUE(fs::exists(dir + "/frames/disks_000001.png"));
}

TEST(RunFrames, RunThatCannotDrawFailsBeforeItStarts) {
  const fs::path d = temp_dir();
  const std::string scene = tiny_scene(d);
  const std::string dir = (d / "run").string();
  Result r = sh("RATCHET_OSMESA_LIBRARY=libOSMesa-not-installed.so.8 '" + std::string(RATCHET_CLI) + "' run " +
                scene + " --out '" + dir + "' --snapshot-every 1");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("--snapshot-every needs OSMesa"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("apt-get install libosmesa6"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("preparing"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir)) << "nothing is written by a run that cannot start";

  r = ratchet("run " + scene + " --out '" + dir + "' --snapshot-every 1 --snapshot-view sideways");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--snapshot-view 'sideways'"), std::string::npos) << r.output;
  r = ratchet("run " + scene + " --out '" + dir + "' --snapshot-every 1 --snapshot-size 5");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--snapshot-size 5x5"), std::string::npos) << r.output;
  r = ratchet("run " + scene + " --out '" + dir + "' --snapshot-every 1 --snapshot-view vortex");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("output.fields=true"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir));
  // With the fields on, the vortex view works.
  r = ratchet("run " + scene + " --quiet --cycles 1 --out '" + dir +
              "' --snapshot-every 1 --snapshot-view vortex --snapshot-size 200 --set output.fields=true");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(read_png(dir + "/frames/vortex_000001.png").w, 200);
}

// The renderer kept across frames draws what a new one draws (no state leaks
// from one picture into the next).
TEST(RunFrames, ReusedRendererMatchesAFreshOne) {
  const ViewData& d = golden_input();
  OffscreenRenderer r(480, 360);
  for (SnapshotView v : {SnapshotView::contacts, SnapshotView::loop, SnapshotView::vortex, SnapshotView::contacts}) {
    const RenderedImage again = r.render(d, v, default_params(v));
    const RenderedImage fresh = render_offscreen(d, v, 480, 360);
    EXPECT_TRUE(compare(to_image(again), to_image(fresh), 0).exact()) << to_string(v);
  }
}

}  // namespace
}  // namespace ratchet::test

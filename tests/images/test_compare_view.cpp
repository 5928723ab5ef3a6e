// The ratchet-contact view and `ratchet snapshot --compare`: the arrows sit
// at the contacts, the ratchet contacts in their age's colour; the pair is
// two pictures of one sample (the same in both halves before loading, apart
// after it), deterministic; the difference picture is B minus A.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "fixture.h"
#include "ratchet/draw/ratchet_layer.h"

namespace ratchet::test {
namespace {

int run(const std::string& args, std::string* out = nullptr) {
  const std::string cmd = "env -u DISPLAY '" RATCHET_SNAPSHOT_CLI "' " + args + " 2>&1";
  std::string text;
  std::FILE* p = popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, n);
  const int st = pclose(p);
  if (out) *out = text;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::string tiny_scene() {
  const std::string path = out_dir() + "/compare_tiny.json";
  std::ofstream(path) << R"({"name": "tiny", "particles": {"count": 60}, "contact": {"mu": 0.3},
      "loading": {"t0": 300}, "analysis": {"samples_per_cycle": 60}, "output": {"series_per_cycle": 20}})";
  return path;
}

// One half of a side-by-side picture.
Image half(const Image& im, int which) {
  Image h{im.w / 2, im.h, {}};
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < h.w; ++x)
      for (int c = 0; c < 3; ++c) h.rgb.push_back(im.rgb[3 * (static_cast<std::size_t>(y) * im.w + x + which * h.w) + c]);
  return h;
}

// The golden input: its ratchet list after one more cycle (2 cycles in the
// checkpoint, no tracker in format 3: the view's golden is drawn from the
// re-run input, format 4). Here: every drawn ratchet arrow is centred on its
// contact point and coloured by its age.
TEST(RatchetView, ArrowsAtTheContactsColouredByAge) {
  const ViewData& d = golden_input();
  ASSERT_FALSE(d.snapshot.ratchet.empty()) << "the image tests' input has no ratchet list (scripts/regen_goldens.sh --input)";
  draw::DrawParams p = default_params(SnapshotView::ratchet);
  const draw::RatchetArrows a = draw::ratchet_arrows(d.snapshot, p, 1000.0);
  ASSERT_TRUE(a.valid);
  EXPECT_EQ(a.sliding, static_cast<int>(d.snapshot.ratchet.size()));
  int old = 0;
  for (const RatchetContact& c : d.snapshot.ratchet) old += c.age >= d.snapshot.ratchet_cycles;
  EXPECT_EQ(a.ratchet, old);
  // Shafts are every third segment at most (arrows too short for heads have none):
  // each shaft's midpoint is a contact point.
  std::size_t matched = 0;
  for (const auto& s : a.segments) {
    const double mx = 0.5 * (s.x0 + s.x1), my = 0.5 * (s.y0 + s.y1);
    for (const RatchetContact& c : d.snapshot.ratchet)
      if (std::hypot(mx - c.cx, my - c.cy) < 1e-6) {
        ++matched;
        const bool is_old = c.age >= a.K;
        const draw::Rgba8 want = draw::to_rgba8(is_old ? draw::ratchet_age_color(c.age, a.K, a.max_age) : p.ratchet_young_color);
        EXPECT_TRUE(s.color == want);
        break;
      }
  }
  EXPECT_EQ(matched, d.snapshot.ratchet.size());
}

// The pair: one sample (before loading, A and B are the same state, bit for
// bit), apart after loading under two laws; the picture is deterministic.
TEST(SnapshotCompare, PairIsOneSampleTwiceAndDeterministic) {
  const std::string scene = tiny_scene(), dir = out_dir();
  SnapshotOptions o;
  o.input = scene;
  o.compare = "contact.tangential=objective";
  o.quiet = true;
  const ComparePair p0 = load_compare_pair(o, {});
  EXPECT_EQ(p0.a.snapshot.x, p0.b.snapshot.x);
  EXPECT_EQ(p0.a.snapshot.y, p0.b.snapshot.y);
  EXPECT_EQ(p0.a.snapshot.phi, p0.b.snapshot.phi);
  o.cycles = 2;
  const ComparePair p2 = load_compare_pair(o, {});
  EXPECT_NE(p2.a.snapshot.x, p2.b.snapshot.x);
  ASSERT_EQ(p2.a.cycles.size(), 2u);
  EXPECT_NE(p2.a.cycles.back().gamma_p, p2.b.cycles.back().gamma_p);
  // B - A: the difference of the positions, B's minus A's.
  const ViewData d = difference_view(p2, o.compare);
  ASSERT_EQ(d.snapshot.dx.size(), d.snapshot.x.size());
  for (std::size_t k = 0; k < d.snapshot.x.size(); ++k) {
    EXPECT_EQ(d.snapshot.dx[k], p2.b.snapshot.x[k] - p2.a.snapshot.x[k]);
    EXPECT_EQ(d.snapshot.dy[k], p2.b.snapshot.y[k] - p2.a.snapshot.y[k]);
  }
  std::string out;
  for (const char* name : {"pair_a.png", "pair_b.png"})
    ASSERT_EQ(0, run("'" + scene + "' --compare contact.tangential=objective --cycles 2 --view ratchet --size 960x480 "
                     "--quiet --out '" + dir + "/" + name + "'", &out)) << out;
  const Image a = read_png(dir + "/pair_a.png"), b = read_png(dir + "/pair_b.png");
  ASSERT_EQ(a.w, 960);
  EXPECT_TRUE(compare(a, b, 0).exact());
  EXPECT_FALSE(compare(half(a, 0), half(a, 1), 0).exact());
  ASSERT_EQ(0, run("'" + scene + "' --compare contact.tangential=objective --difference --cycles 2 --size 480x480 "
                   "--quiet --out '" + dir + "/difference.png'", &out)) << out;
  EXPECT_EQ(read_png(dir + "/difference.png").w, 480);
}

// The pair as scripts/regen_goldens.sh renders it: the image tests' scene,
// two cycles under each law, the ratchet view side by side.
TEST(SnapshotCompare, PairMatchesItsGolden) {
  const std::string out_png = out_dir() + "/compare_ratchet.png";
  std::string out;
  ASSERT_EQ(0, run("'" + golden_dir() + "/input/scene.json' --compare contact.tangential=objective --cycles 2 --view "
                   "ratchet --size 960x480 --quiet --out '" + out_png + "'", &out)) << out;
  const Image got = read_png(out_png), want = read_png(golden_dir() + "/compare_ratchet.png");
  ASSERT_GT(want.w, 0) << "scripts/regen_goldens.sh writes assets/golden/compare_ratchet.png";
  const Diff diff = compare(got, want, kThreshold);
  EXPECT_TRUE(within_tolerance(diff)) << "max " << diff.max << ", mean " << diff.mean << ", " << diff.over
                                      << " pixels off; picture: " << out_png << " (if intended: scripts/regen_goldens.sh)";
}

TEST(SnapshotCompare, BadUseIsRefused) {
  const std::string scene = tiny_scene(), dir = out_dir();
  std::string out;
  EXPECT_EQ(2, run("'" + scene + "' --compare contact.k_n=3e6 --quiet --out '" + dir + "/x.png'", &out));
  EXPECT_NE(out.find("fixes contact.k_n"), std::string::npos) << out;
  EXPECT_EQ(2, run("'" + scene + "' --compare contact.mu=0.2 --view loop --quiet --out '" + dir + "/x.png'", &out));
  EXPECT_NE(out.find("scene views"), std::string::npos) << out;
  EXPECT_EQ(2, run("'" + scene + "' --difference --quiet --out '" + dir + "/x.png'", &out));
  EXPECT_NE(out.find("needs --compare"), std::string::npos) << out;
  EXPECT_EQ(2, run("'" + golden_dir() + "/input' --compare contact.mu=0.2 --quiet --out '" + dir + "/x.png'", &out));
  EXPECT_NE(out.find("not a scene"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.png"));
}

}  // namespace
}  // namespace ratchet::test

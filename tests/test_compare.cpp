// ratchet run --compare: one prepared sample run twice, differing in one key
// (docs/outputs.md#compare).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_util.h"

namespace fs = std::filesystem;
using ratchet::test::slurp;
using ratchet::test::test_name;

namespace {

int run(const std::string& args, std::string* output = nullptr) { return ratchet::test::run_cli(args, output, "compare"); }

fs::path scene_file(const std::string& body) {
  const fs::path p = fs::path(::testing::TempDir()) / ("ratchet_compare_" + test_name() + ".json");
  std::ofstream(p) << body;
  return p;
}
// The tiny scene of the CLI tests, with friction enough that the laws differ.
const char* kTiny =
    R"({"name": "tiny", "particles": {"count": 60}, "contact": {"mu": 0.3}, "loading": {"t0": 300, "cycles": 3},
        "analysis": {"samples_per_cycle": 60}, "output": {"series_per_cycle": 20, "checkpoint_every": 1}})";

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) v.push_back(l);
  return v;
}

}  // namespace

// Both runs reproducible; A is the plain run of the scene from the prepared
// sample (and from the scene itself); B differs, and only in its key.
TEST(Compare, OnePackingTwoLaws) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_compare_pair";
  fs::remove_all(tmp);
  const fs::path scene = scene_file(kTiny);
  const std::string cmp = " --compare contact.tangential=objective";
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet" + cmp + " --out " + (tmp / "one").string()));
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet" + cmp + " --out " + (tmp / "two").string()));
  for (const char* f : {"A/cycles.csv", "B/cycles.csv", "A/series.csv", "B/series.csv", "compare.csv"})
    EXPECT_EQ(slurp(tmp / "one" / f), slurp(tmp / "two" / f)) << f;
  // Again into the same directory: refused before anything runs, unless --force.
  std::string out;
  const std::string before = slurp(tmp / "one" / "A" / "cycles.csv");
  EXPECT_EQ(2, run("run " + scene.string() + " --quiet" + cmp + " --out " + (tmp / "one").string(), &out));
  EXPECT_NE(out.find("holds a comparison already"), std::string::npos) << out;
  EXPECT_EQ(before, slurp(tmp / "one" / "A" / "cycles.csv"));
  // A: the scene run from the prepared sample, and the scene run directly.
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --set particles.packing=" +
                   (tmp / "one" / "prepared.ckpt").string() + " --set prep.start=as_prepared --out " +
                   (tmp / "plain").string()));
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --out " + (tmp / "direct").string()));
  EXPECT_EQ(slurp(tmp / "one" / "A" / "cycles.csv"), slurp(tmp / "plain" / "cycles.csv"));
  EXPECT_EQ(slurp(tmp / "one" / "A" / "cycles.csv"), slurp(tmp / "direct" / "cycles.csv"));
  // B: the same sample under the other law, and nothing else changed.
  ASSERT_EQ(0, run("run " + scene.string() + " --quiet --set contact.tangential=objective --set particles.packing=" +
                   (tmp / "one" / "prepared.ckpt").string() + " --set prep.start=as_prepared --out " +
                   (tmp / "plain_b").string()));
  EXPECT_EQ(slurp(tmp / "one" / "B" / "cycles.csv"), slurp(tmp / "plain_b" / "cycles.csv"));
  EXPECT_NE(slurp(tmp / "one" / "A" / "cycles.csv"), slurp(tmp / "one" / "B" / "cycles.csv"));
  const auto a = lines(slurp(tmp / "one" / "A" / "scene.json")), b = lines(slurp(tmp / "one" / "B" / "scene.json"));
  ASSERT_EQ(a.size(), b.size());
  int differ = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k] != b[k]) {
      ++differ;
      EXPECT_NE(b[k].find("objective"), std::string::npos) << b[k];
    }
  EXPECT_EQ(differ, 1);
  // The table: a row per cycle, d_gamma_p = B - A.
  const auto t = lines(slurp(tmp / "one" / "compare.csv"));
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0].rfind("cycle,gamma_p_a,gamma_p_b,d_gamma_p,", 0), 0u) << t[0];
  for (std::size_t k = 1; k < t.size(); ++k) {
    std::stringstream ss(t[k]);
    std::string f;
    std::vector<double> v;
    while (std::getline(ss, f, ',')) v.push_back(std::stod(f));
    ASSERT_EQ(v.size(), 12u);
    EXPECT_EQ(v[0], static_cast<double>(k));
    EXPECT_DOUBLE_EQ(v[3], v[2] - v[1]);
  }
}

// Keys the sample fixes, a value the scene has already, a malformed
// argument: bad input (exit 2), nothing written.
TEST(Compare, RefusesWhatOneSampleCannotDiffer) {
  const fs::path tmp = fs::path(::testing::TempDir()) / "ratchet_compare_bad";
  fs::remove_all(tmp);
  const fs::path scene = scene_file(kTiny);
  struct Case {
    const char* arg;
    const char* message;
  } cases[] = {{"contact.k_n=3e6", "fixes contact.k_n"},
               {"loading.p0=1e-3", "fixes loading.p0"},
               {"particles.seed=4", "fixes particles.seed"},
               {"prep.mu=0.2", "fixes prep.mu"},
               {"integration.disk_order=input", "fixes integration.disk_order"},
               {"contact.tangential=classic", "would be the same run"},
               {"contact.mu", "expected KEY=VALUE"},
               {"contact.no_such_key=1", "no_such_key"}};
  for (const Case& c : cases) {
    std::string out;
    EXPECT_EQ(2, run("run " + scene.string() + " --quiet --compare " + c.arg + " --out " + tmp.string(), &out)) << c.arg;
    EXPECT_NE(out.find(c.message), std::string::npos) << c.arg << ": " << out;
    EXPECT_FALSE(fs::exists(tmp)) << c.arg;
  }
}

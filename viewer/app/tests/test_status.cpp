// The status bar's warnings, on synthetic series whose answer is known.
#include <gtest/gtest.h>

#include "../status.h"

namespace ratchet::viewer {
namespace {

std::vector<SeriesSample> steady(int n, double p0, double wall_error, double kinetic) {
  std::vector<SeriesSample> s(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    s[k].sigma1 = s[k].sigma2 = p0;
    // An alternating error has rms |wall_error| exactly.
    s[k].sigma1_wall = p0 + (k % 2 ? wall_error : -wall_error);
    s[k].sigma2_wall = p0;
    s[k].kinetic = kinetic;
  }
  return s;
}

bool mentions(const std::vector<std::string>& w, const std::string& what) {
  for (const auto& m : w)
    if (m.find(what) != std::string::npos) return true;
  return false;
}

TEST(Status, QuietRunHasNoWarnings) {
  const StatusInputs in{0.5e-6, 1e-6, 1000.0, 100};
  EXPECT_TRUE(run_warnings(steady(300, 1000.0, 0.3, 1e-9), in).empty());  // 3e-4 P0: the shipped walls
}

TEST(Status, TimeStepNearItsBound) {
  const StatusInputs in{0.95e-6, 1e-6, 1000.0, 100};
  const auto w = run_warnings({}, in);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(mentions(w, "0.95 of its stability bound"));
  EXPECT_TRUE(run_warnings({}, StatusInputs{0.89e-6, 1e-6, 1000.0, 100}).empty());
}

TEST(Status, RingingWallNamesTheWallAndTheFix) {
  const StatusInputs in{0.5e-6, 1e-6, 1000.0, 100};
  const auto w = run_warnings(steady(300, 1000.0, 80.0, 1e-9), in);  // 8 % of P0 rms on wall 1
  ASSERT_EQ(w.size(), 1u);
  EXPECT_TRUE(mentions(w, "wall 1 misses its stress by 8.0 %"));
  EXPECT_TRUE(mentions(w, "walls.damping_ratio"));
  EXPECT_TRUE(run_warnings(steady(300, 1000.0, 40.0, 1e-9), in).empty());  // 4 %: below the threshold
}

TEST(Status, KineticEnergyRunningAway) {
  const StatusInputs in{0.5e-6, 1e-6, 1000.0, 100};
  auto s = steady(300, 1000.0, 0.0, 1e-9);
  s.back().kinetic = 2e-8;  // x20 against the same phase one cycle before
  EXPECT_TRUE(mentions(run_warnings(s, in), "kinetic energy x20"));
  s.back().kinetic = 5e-9;  // x5: quasi-static variation
  EXPECT_TRUE(run_warnings(s, in).empty());
}

}  // namespace
}  // namespace ratchet::viewer

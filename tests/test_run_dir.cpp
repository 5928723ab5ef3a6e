// The run directory's summary.json reader (ratchet/run_dir.h): the keys a
// sweep reads, their defaults, NaN for a null, and the errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ratchet/run_dir.h"
#include "test_util.h"

namespace fs = std::filesystem;
using namespace ratchet;

namespace {

fs::path run_with_summary(const std::string& text) {
  const fs::path d = fs::path(::testing::TempDir()) / ("ratchet_run_dir_" + test::test_name());
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / run_dir::kSummary) << text;
  return d;
}

}  // namespace

TEST(RunDir, ReadsTheSummaryKeysASweepReads) {
  const fs::path d = run_with_summary(R"({
    "status": "finished", "cycles": 12,
    "regime": {"name": "ratcheting", "rate": 2.5e-05, "rate_error": 1e-06, "gamma_r": 0.003, "reason": "x"},
    "late_means": {"note": "means", "m_r": 0.25, "zeta": 1.5, "rattlers": 7.0, "z_nr": null},
    "preparation": {"phi": 0.84, "z": 3.9, "z_nr": 4.1, "rattler_fraction": 0.05, "start": "compress"},
    "vortex": {"mean_cells_per_cycle": 3.5, "mean_lifetime": 2.25, "max_lifetime": 9,
               "persistence": {"lags": [{"lag": 2, "c_nonaffine": 0.1, "c_vorticity": 0.2},
                                        {"lag": 1, "c_nonaffine": 0.7, "c_vorticity": null}]}},
    "window": {"first_cycle": 4, "steady": true},
    "wall_clock_s": 1.75, "cpu_s": 3.25})");
  const run_dir::Summary s = run_dir::read_summary(d.string());
  EXPECT_EQ(s.status, "finished");
  ASSERT_TRUE(s.cycles.has_value());
  EXPECT_EQ(*s.cycles, 12);
  EXPECT_EQ(s.regime, "ratcheting");
  EXPECT_EQ(s.rate, 2.5e-05);
  EXPECT_EQ(s.rate_error, 1e-06);
  EXPECT_EQ(s.gamma_r, 0.003);
  EXPECT_EQ(s.late_means.at("m_r"), 0.25);
  EXPECT_EQ(s.late_means.at("zeta"), 1.5);
  EXPECT_EQ(s.late_means.at("rattlers"), 7.0);
  EXPECT_TRUE(std::isnan(s.late_means.at("z_nr")));  // a NaN is written as null
  EXPECT_EQ(s.late_means.count("note"), 0u);
  ASSERT_TRUE(s.preparation.has_value());
  EXPECT_EQ(s.preparation->phi, 0.84);
  EXPECT_EQ(s.preparation->z_nr, 4.1);
  EXPECT_EQ(s.preparation->rattler_fraction, 0.05);
  ASSERT_TRUE(s.vortex.has_value());
  EXPECT_EQ(s.vortex->mean_cells_per_cycle, 3.5);
  EXPECT_EQ(s.vortex->mean_lifetime, 2.25);
  EXPECT_EQ(s.vortex->max_lifetime, 9);
  EXPECT_EQ(s.vortex->c_nonaffine_lag1, 0.7);
  EXPECT_TRUE(std::isnan(s.vortex->c_vorticity_lag1));
  ASSERT_TRUE(s.window.has_value());
  EXPECT_EQ(s.window->first_cycle, 4);
  EXPECT_TRUE(s.window->steady);
  EXPECT_EQ(s.wall_clock_s, 1.75);
  EXPECT_EQ(s.cpu_s, 3.25);
}

TEST(RunDir, ASummaryWithoutTheOptionalGroupsReadsAsTheDefaults) {
  // What a run that failed early leaves: a status and little else.
  const run_dir::Summary s = run_dir::read_summary(run_with_summary(R"({"status": "failed: x"})").string());
  EXPECT_EQ(s.status, "failed: x");
  EXPECT_FALSE(s.cycles.has_value());
  EXPECT_EQ(s.regime, "");
  EXPECT_EQ(s.rate, 0.0);
  EXPECT_TRUE(s.late_means.empty());
  EXPECT_FALSE(s.preparation.has_value());
  EXPECT_FALSE(s.vortex.has_value());
  EXPECT_FALSE(s.window.has_value());
  EXPECT_EQ(s.wall_clock_s, 0.0);
  EXPECT_EQ(s.cpu_s, 0.0);
}

TEST(RunDir, AnUnreadableSummaryThrowsNamingTheFile) {
  for (const char* text : {"{\"status\": ", "[1, 2]", R"({"cycles": "many"})"}) {
    SCOPED_TRACE(text);
    const fs::path d = run_with_summary(text);
    try {
      run_dir::read_summary(d.string());
      ADD_FAILURE() << "no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find((d / "summary.json").string()), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(run_dir::read_summary((fs::path(::testing::TempDir()) / "ratchet_run_dir_none").string()),
               std::invalid_argument);
}

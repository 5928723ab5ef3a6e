// `ratchet vortex`: the cells of a run found again from its saved fields.
// With the default parameters it must reproduce the run's own files byte
// for byte (the box comes back from the strains, the tracking from nothing),
// so any other parameter's result is the same analysis with that one change.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ratchet/simulation.h"
#include "ratchet/vortex.h"
#include "test_util.h"

namespace fs = std::filesystem;
using ratchet::test::slurp;

namespace {
int run(const std::string& args, std::string* out = nullptr) { return ratchet::test::run_cli(args, out, "vortex"); }

// The n400 scene's 400 shipped disks, fast loading: cells in every cycle.
// One run per test: ctest runs each test in its own process, concurrently.
const fs::path& made_run() {
  static const fs::path dir = [] {
    const fs::path d = fs::path(::testing::TempDir()) / ("ratchet_vortex_cmd_run_" + ratchet::test::test_name());
    fs::remove_all(d);
    EXPECT_EQ(0, run("run n400 --quiet --cycles 4 --out " + d.string() +
                     " --set loading.t0=2000 --set output.fields=true"));
    return d;
  }();
  return dir;
}

std::vector<std::vector<double>> rows(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> r;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c;
    r.emplace_back();
    while (std::getline(ss, c, ',')) r.back().push_back(std::stod(c));
  }
  return r;
}
}  // namespace

TEST(VortexCmd, DefaultParametersReproduceTheRunsOwnFiles) {
  const fs::path& d = made_run();
  const fs::path out = fs::path(::testing::TempDir()) / "ratchet_vortex_cmd_default";
  fs::remove_all(out);
  std::string msg;
  ASSERT_EQ(0, run("vortex " + d.string() + " --out " + out.string(), &msg)) << msg;
  const std::string own = slurp(d / "vortex.csv");
  ASSERT_GT(std::count(own.begin(), own.end(), '\n'), 4);  // header + 4 cycles
  EXPECT_EQ(own, slurp(out / "vortex.csv"));
  EXPECT_EQ(slurp(d / "vortex_lives.csv"), slurp(out / "vortex_lives.csv"));
  // The cells at full precision: the same cells (ids, senses, nodes, ages);
  // the box rebuilt from the strains differs from the run's at round-off,
  // so the positions and sizes agree to ~1e-15, not bit for bit.
  for (int c = 1; c <= 4; ++c) {
    char name[64];
    std::snprintf(name, sizeof name, "fields/cells_%06d.csv", c);
    const auto a = rows(d / name), b = rows(out / name);
    ASSERT_EQ(a.size(), b.size()) << name;
    for (std::size_t k = 0; k < a.size(); ++k)
      for (std::size_t m = 0; m < a[k].size(); ++m)
        EXPECT_NEAR(a[k][m], b[k][m], 1e-12 * std::abs(a[k][m]) + 1e-300) << name << " row " << k << " col " << m;
  }
  EXPECT_NE(msg.find("4 cycles re-analysed"), std::string::npos) << msg;
}

TEST(VortexCmd, KernelAndThresholdAreTheOnesAskedFor) {
  const fs::path& d = made_run();
  const fs::path out = fs::path(::testing::TempDir()) / "ratchet_vortex_cmd_k3";
  fs::remove_all(out);
  ASSERT_EQ(0, run("vortex " + d.string() + " --kernel 3 --threshold 0.5 --out " + out.string()));
  // Independently: the library on cycle 2's field, box from the checkpoint's
  // L_k0 and cycle 2's strains, kernel 3 mean spacings.
  const auto disp = rows(d / "fields/displacement_000002.csv");
  std::vector<double> x, y, dx, dy;
  std::vector<std::uint8_t> rattler;  // column 6: the run's rattlers of the cycle, left out
  for (const auto& r : disp)
    x.push_back(r[1]), y.push_back(r[2]), dx.push_back(r[4]), dy.push_back(r[5]), rattler.push_back(r[6] != 0);
  const auto cyc = rows(d / "cycles.csv");  // cycle,t,gamma_p,rate,eps1,eps2,...
  const ratchet::Simulation sim = ratchet::Simulation::load_checkpoint((d / "checkpoint.bin").string());
  const double w = sim.loading_box(0) * (1 - cyc[1][4]), h = sim.loading_box(1) * (1 - cyc[1][5]);
  ratchet::VortexParams p;
  p.kernel = 3 * std::sqrt(w * h / static_cast<double>(x.size()));
  p.okubo_weiss_k = 0.5;
  const auto cells = ratchet::find_vortex_cells(x, y, dx, dy, w, h, p, rattler);
  const auto got = rows(out / "vortex.csv");
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[1][1], static_cast<double>(cells.cells.size()));
  const auto def = rows(d / "vortex.csv");
  EXPECT_NE(got[1][6], def[1][6]) << "omega_rms should change with a 3x wider kernel";
  const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_GE(s["max_lifetime"].get<int>(), 1);
}

TEST(VortexCmd, BadInputIsNamed) {
  std::string msg;
  EXPECT_EQ(2, run("vortex /nonexistent/run", &msg));
  EXPECT_NE(msg.find("not a run directory"), std::string::npos) << msg;
  const fs::path& d = made_run();
  EXPECT_EQ(2, run("vortex " + d.string() + " --out " + d.string(), &msg));
  EXPECT_NE(msg.find("overwritten"), std::string::npos) << msg;
  EXPECT_EQ(2, run("vortex " + d.string() + " --kernel -1", &msg));
  // A run without fields.
  const fs::path nf = fs::path(::testing::TempDir()) / "ratchet_vortex_cmd_nofields";
  fs::remove_all(nf);
  ASSERT_EQ(0, run("run n400 --quiet --cycles 1 --out " + nf.string() + " --set loading.t0=500"));
  EXPECT_EQ(2, run("vortex " + nf.string(), &msg));
  EXPECT_NE(msg.find("output.fields=true"), std::string::npos) << msg;
}

// ratchet run --compare: docs/outputs.md#compare.
#include "compare.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "ratchet/durable_file.h"
#include "ratchet/run_dir.h"
#include "ratchet/scene_io.h"

namespace fs = std::filesystem;

namespace ratchet {

int run_compare(const Scene& scene, const CompareOptions& opt, const CompareDrive& drive) {
  const Scene b_scene = compare_scene(scene, opt.assignment);
  validate(b_scene);
  // The time steps of both before anything runs (a dt above B's bound is bad input now).
  Simulation::time_scales(scene);
  Simulation::time_scales(b_scene);
  const fs::path dir = opt.dir;
  for (const char* f : {"compare.csv", "A/cycles.csv", "B/cycles.csv"})
    if (fs::exists(dir / f) && !opt.force)
      throw std::invalid_argument("'" + opt.dir + "' holds a comparison already (" + f +
                                  "): choose another --out, or pass --force to overwrite it");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory '" + opt.dir + "': " + ec.message());
  fs::remove(dir / "compare.csv");
  // The sample: the scene's own prepared checkpoint, or prepared here once.
  std::string sample = scene.particles.packing;
  if (scene.prep.start != PrepStart::as_prepared) {
    sample = (dir / "prepared.ckpt").string();
    if (!opt.quiet) std::fprintf(stderr, "compare: preparing the sample once (%s)\n", sample.c_str());
    Simulation prep(scene);
    prep.prepare();
    prep.save_checkpoint(sample);
  }
  auto from_sample = [&](Scene s) {
    s.particles.packing = sample;
    s.prep.start = PrepStart::as_prepared;
    return s;
  };
  int status = 0;
  const std::pair<const char*, Scene> runs[2] = {{"A", from_sample(scene)}, {"B", from_sample(b_scene)}};
  for (const auto& [name, s] : runs) {
    const std::string out_dir = (dir / name).string();
    if (!opt.quiet) std::fprintf(stderr, "compare: run %s in %s\n", name, out_dir.c_str());
    Simulation sim(s);
    RunOutput out = RunOutput::create(out_dir, sim, opt.force);
    sim.prepare();
    out.prepared(sim);
    const int rc = drive(sim, out, s.loading.cycles);
    if (rc != 0) status = status ? status : rc;
    if (rc == 130) break;  // interrupted: B is not started
  }
  write_compare_table(opt.dir);
  nlohmann::ordered_json j;
  j["compare"] = opt.assignment;
  j["sample"] = sample;
  j["a"] = (dir / "A").string();
  j["b"] = (dir / "B").string();
  j["table"] = (dir / "compare.csv").string();
  write_file_durably((dir / "compare.json").string(), j.dump(2) + "\n", "compare.json");
  if (!opt.quiet) std::fprintf(stderr, "compare: table in %s\n", (dir / "compare.csv").string().c_str());
  return status;
}

void write_compare_table(const std::string& dir) {
  const fs::path d = dir;
  run_dir::Columns c[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path f = d / (k ? "B" : "A") / run_dir::kCycles;
    if (fs::exists(f)) c[k] = run_dir::read_columns(f.string());
  }
  const std::size_t n = std::min(c[0]["cycle"].size(), c[1]["cycle"].size());
  std::string text =
      "cycle,gamma_p_a,gamma_p_b,d_gamma_p,m_r_a,m_r_b,zeta_a,zeta_b,dissipation_a,dissipation_b,"
      "ratchet_contacts_a,ratchet_contacts_b\n";
  char row[512];
  for (std::size_t i = 0; i < n; ++i) {
    auto v = [&](int k, const char* col) {
      const auto it = c[k].find(col);
      return it == c[k].end() || i >= it->second.size() ? 0.0 : it->second[i];
    };
    std::snprintf(row, sizeof row, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d\n",
                  static_cast<int>(v(0, "cycle")), v(0, "gamma_p"), v(1, "gamma_p"), v(1, "gamma_p") - v(0, "gamma_p"),
                  v(0, "m_r"), v(1, "m_r"), v(0, "zeta"), v(1, "zeta"), v(0, "friction") + v(0, "viscous"),
                  v(1, "friction") + v(1, "viscous"), static_cast<int>(v(0, "ratchet_contacts")),
                  static_cast<int>(v(1, "ratchet_contacts")));
    text += row;
  }
  write_file_durably((d / "compare.csv").string(), text, "compare.csv");
}

}  // namespace ratchet

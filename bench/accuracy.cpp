// ratchet-accuracy: the measurements behind docs/accuracy.md (run by
// scripts/accuracy.sh, which also makes the plots). Three subcommands, each
// writing CSV:
//   impact  two equal disks colliding head on, for each integrator and time
//           step (as a fraction of the scene's stability bound): restitution,
//           contact duration and peak overlap against an independent RK4
//           integration of the same 1D equation at a tiny step;
//   lens    the segment area: the series of contact_law.h against the angle
//           formula, error (against a long-double series) and cost per call,
//           and the distribution of u = h/R in prepared packings;
//   cycles  a scene through prepare() and N loading cycles: per-cycle records,
//           the gamma(t) series and the CPU time of each cycle.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "contact_law.h"
#include "impact_rk4.h"
#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"
#include "world.h"

using namespace ratchet;

namespace {

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

FILE* open_out(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write '" + path + "'");
  return f;
}

// ------------------------------------------------------------------ impact

// The scene's disks: mean radius, density and k_n of the shipped scenes.
constexpr double kR = 0.01, kDensity = 25.0, kKn = 2e6;

struct Impact {
  double restitution = NAN, duration = NAN, peak = NAN;
  long long steps = 0;
};

double disk_mass() { return kDensity * M_PI * kR * kR; }
double t_s() { return std::sqrt(disk_mass() / kKn); }

// RK4 at h = 1e-4 t_s (tests/impact_rk4.h; its error is far below every
// error measured here: halving h changes nothing in 10 digits).
Impact reference(double v0, double gamma_n) {
  const ratchet::test::ImpactRk4 k =
      ratchet::test::impact_rk4(kR, kKn, 0.5 * disk_mass(), v0, gamma_n, 1e-4 * t_s(), 1e4 * t_s());
  Impact r;
  r.restitution = k.restitution;
  r.duration = k.duration / t_s();
  r.peak = k.peak / kR;
  return r;
}

Impact simulate(Integrator kind, double dt, double v0, double gamma_n) {
  World w;
  w.disks.resize(2);
  // Close enough that the approach takes ~2 t_s (the skin still sees it).
  const double gap = 2.0 * v0 * t_s();
  const double x[2] = {0.05 - kR - gap, 0.05 + kR + gap}, v[2] = {v0, -v0};
  for (int i = 0; i < 2; ++i) {
    w.disks.r[i] = kR;
    w.disks.inv_m[i] = 1.0 / disk_mass();
    w.disks.inv_I[i] = 2.0 / (disk_mass() * kR * kR);
    w.disks.x[i] = x[i];
    w.disks.y[i] = 0.05;
    w.disks.vx[i] = v[i];
  }
  w.walls.L[0] = w.walls.L[1] = 0.1;
  w.walls.mass[0] = w.walls.mass[1] = 1e30;
  w.contacts.set_skin(0.2 * kR);
  w.law.k_n = kKn;
  w.law.gamma_n = gamma_n;
  w.start(kind, dt);
  Impact r;
  double t_on = -1, t_off = -1, peak = 0, prev = 2 * gap;
  const long long max_steps = std::llround(1e3 * t_s() / dt);
  for (long long s = 0; s < max_steps && t_off < 0; ++s) {
    w.step();
    const double g = (w.disks.x[1] - w.disks.x[0]) - 2 * kR;
    // Onset and release interpolated linearly between steps, as the reference.
    if (g < 0 && t_on < 0) t_on = w.clock.time - dt * g / (g - prev);
    if (g >= 0 && t_on >= 0) t_off = w.clock.time - dt * g / (g - prev);
    peak = std::max(peak, -g);
    prev = g;
    ++r.steps;
  }
  // A few steps more: Gear's corrector still acts on the step after release.
  for (int s = 0; s < 5; ++s) w.step();
  r.restitution = (w.disks.vx[1] - w.disks.vx[0]) / (2 * v0);
  r.duration = (t_off - t_on) / t_s();
  r.peak = peak / kR;
  return r;
}

int cmd_impact(const std::string& out) {
  FILE* f = open_out(out);
  std::fprintf(f, "case,v0,inv_gamma_n,integrator,dt_fraction,dt_over_ts,steps_per_ts,restitution,duration_ts,"
                  "peak_overlap_R,ref_restitution,ref_duration_ts,ref_peak_overlap_R,err_restitution,"
                  "err_duration,err_peak\n");
  // Two equal disks: omega_max = sqrt(2 k_n / m) exactly as the scene's bound
  // uses (normal mode; mu = 0 here, so no tangential mode).
  const double omega = std::sqrt(2 * kKn / disk_mass());
  struct Case {
    const char* name;
    double v0, inv_gamma_n;  // m/s, t_s
  };
  // scene: the shipped scenes' damping (1/gamma_n = 400 t_s), at a speed
  // giving a peak overlap ~1e-3 R like the packing at P0 = 6e-4 k_n;
  // damped: restitution ~0.5 (1/gamma_n = 20 t_s against a contact of ~26 t_s); fast: 10x the speed.
  const Case cases[] = {{"scene", 0.002, 400.0}, {"damped", 0.002, 20.0}, {"fast", 0.02, 400.0}};
  const double fractions[] = {0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 1.0};
  for (const Case& c : cases) {
    const double gamma_n = 1.0 / (c.inv_gamma_n * t_s());
    const Impact ref = reference(c.v0, gamma_n);
    for (Integrator kind : {Integrator::gear5, Integrator::verlet}) {
      for (double fr : fractions) {
        const double dt = fr * TimeIntegrator::stability_limit(kind) / omega;
        const Impact s = simulate(kind, dt, c.v0, gamma_n);
        std::fprintf(f, "%s,%g,%g,%s,%g,%.6g,%.6g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.4e,%.4e,%.4e\n", c.name,
                     c.v0, c.inv_gamma_n, to_string(kind), fr, dt / t_s(), t_s() / dt, s.restitution, s.duration,
                     s.peak, ref.restitution, ref.duration, ref.peak, std::fabs(s.restitution - ref.restitution),
                     std::fabs(s.duration / ref.duration - 1), std::fabs(s.peak / ref.peak - 1));
      }
    }
  }
  std::fclose(f);
  return 0;
}

// -------------------------------------------------------------------- lens

// f(u) = asin(u) - u sqrt(1 - u^2) (segment area / R^2) by its series in long
// double to 200 terms: the reference, free of the angle formula's cancellation.
long double segment_reference(long double u) {
  long double c = 1.0L, s = 0.0L, p = u * u * u;  // c = C(2k,k)/4^k
  for (int k = 0; k < 200; ++k) {
    s += 2.0L * c * p / (2 * k + 3);
    c *= (2.0L * k + 1) / (2.0L * k + 2);
    p *= u * u;
  }
  return s;
}

// contact_law.h's segment() as shipped, and its two formulas separately
// (R = 1, a = sqrt(1 - u^2)): the angle formula and the series, with 10
// terms (contact_law.h, below u = 0.15) and with 12 (exact to u = 0.25: the
// alternative measured in docs/accuracy.md).
double by_series(double u) { return segment(1.0, u, std::sqrt(1.0 - u * u)); }
double by_angle(double u) { return segment_unit(2.0 * std::atan2(u, std::sqrt(1.0 - u * u))); }
template <int Terms>
double series_only(double u) {
  const double u2 = u * u;
  constexpr double c[12] = {2.0 / 3,         1.0 / 5,          3.0 / 28,         5.0 / 72,
                            35.0 / 704,      63.0 / 1664,      77.0 / 2560,      429.0 / 17408,
                            6435.0 / 311296, 12155.0 / 688128, 46189.0 / 3014656, 88179.0 / 6553600};
  double p = c[Terms - 1];
  for (int k = Terms - 2; k >= 0; --k) p = p * u2 + c[k];
  return u * u2 * p;
}

template <class F>
double ns_per_call(F f, const std::vector<double>& us) {
  double sink = 0.0, best = 1e300;
  for (int rep = 0; rep < 7; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 20; ++k)
      for (double u : us) sink += f(u);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, s * 1e9 / (20.0 * static_cast<double>(us.size())));
  }
  volatile double keep = sink;
  (void)keep;
  return best;
}

int cmd_lens(const std::string& out, const std::vector<std::string>& packings, const std::string& dist_out) {
  FILE* f = open_out(out);
  std::fprintf(f, "u,rel_err_series10,rel_err_series12,rel_err_angle,rel_err_contact_law\n");
  for (double lu = -4.0; lu <= std::log10(0.6) + 1e-9; lu += 0.025) {
    const double u = std::pow(10.0, lu);
    const long double ref = segment_reference(u);
    auto rel = [&](double v) { return static_cast<double>(std::fabs((static_cast<long double>(v) - ref) / ref)); };
    std::fprintf(f, "%.6g,%.4e,%.4e,%.4e,%.4e\n", u, rel(series_only<10>(u)), rel(series_only<12>(u)), rel(by_angle(u)),
                 rel(by_series(u)));
  }
  std::fclose(f);
  // Cost: 2^16 values of u log-uniform in each band, min of 7 repeats.
  std::mt19937_64 rng(1);
  std::printf("band,ns_series10,ns_series12,ns_angle,ns_contact_law\n");
  for (auto [lo, hi] : {std::pair{1e-3, 0.15}, std::pair{0.15, 0.25}, std::pair{0.25, 0.5}}) {
    std::vector<double> us(1 << 16);
    std::uniform_real_distribution<double> lu(std::log(lo), std::log(hi));
    for (double& u : us) u = std::exp(lu(rng));
    std::printf("%g-%g,%.3f,%.3f,%.3f,%.3f\n", lo, hi, ns_per_call(series_only<10>, us),
                ns_per_call(series_only<12>, us), ns_per_call(by_angle, us), ns_per_call(by_series, us));
  }
  if (!dist_out.empty()) {
    FILE* g = open_out(dist_out);
    std::fprintf(g, "packing,contacts,u_median,u_p99,u_max,frac_below_0.15,frac_below_0.25\n");
    for (const std::string& p : packings) {
      const PackingFile k = read_packing(p);
      std::vector<double> us;
      for (std::size_t i = 0; i < k.r.size(); ++i)
        for (std::size_t j = i + 1; j < k.r.size(); ++j) {
          const double d = std::hypot(k.x[i] - k.x[j], k.y[i] - k.y[j]);
          if (d >= k.r[i] + k.r[j]) continue;
          // Half chord over each radius; the larger ratio is the smaller disk's.
          const double ri = k.r[i], rj = k.r[j], rs = ri + rj;
          const double pr = (rs - d) * (d + ri - rj) * (d - ri + rj) * (d + rs);
          const double h = 0.5 * std::sqrt(std::max(pr, 0.0)) / d;
          us.push_back(h / std::min(ri, rj));
        }
      std::sort(us.begin(), us.end());
      auto frac = [&](double u) {
        return static_cast<double>(std::lower_bound(us.begin(), us.end(), u) - us.begin()) /
               static_cast<double>(us.size());
      };
      if (us.empty()) continue;
      std::fprintf(g, "%s,%zu,%.4g,%.4g,%.4g,%.6f,%.6f\n", p.c_str(), us.size(), us[us.size() / 2],
                   us[us.size() * 99 / 100], us.back(), frac(0.15), frac(0.25));
    }
    std::fclose(g);
  }
  return 0;
}

// ------------------------------------------------------------------ cycles

// from: a checkpoint of a prepared packing (--save-prepared): every run of a
// comparison starts from the same state, and only the integrator, the step,
// the law or t0 (the --set keys) differ; update_scene restarts the integrator.
int cmd_cycles(const std::string& scene_arg, const std::vector<std::string>& sets, int cycles,
               const std::string& prefix, const std::string& from, const std::string& save_prepared) {
  Scene scene;
  Simulation sim = [&] {
    if (!from.empty()) {
      Simulation s = Simulation::load_checkpoint(from);
      if (!s.prepared()) throw std::runtime_error("'" + from + "' is not a prepared checkpoint");
      scene = s.scene();
      for (const std::string& a : sets) apply_override(scene, a);
      scene.output.energy = false;
      s.update_scene(scene);
      return s;
    }
    scene = load_scene(find_scene(scene_arg));
    for (const std::string& a : sets) apply_override(scene, a);
    scene.output.energy = false;  // not measured here: its cost would blur the integrators' costs
    return Simulation(scene);
  }();
  const TimeScales ts = sim.scales();
  FILE* series = open_out(prefix + "_series.csv");
  std::fprintf(series, "t_ts,gamma,q_wall,eps1,eps2\n");
  const double p0 = scene.loading.p0 * scene.contact.k_n;
  sim.set_series_sink([&](const SeriesSample& s) {
    std::fprintf(series, "%.8g,%.10e,%.8e,%.10e,%.10e\n", s.t / ts.t_s, s.gamma,
                 (s.sigma2_wall - s.sigma1_wall) / p0, s.eps1, s.eps2);
  });
  FILE* cyc = open_out(prefix + "_cycles.csv");
  std::fprintf(cyc, "cycle,gamma_p,rate,gamma_r,m_r,zeta,a_h,b_l,b_u,sliding_mean,phi,z,cpu_s,wall_s\n");
  std::string status = "ok";
  const double c_prep = cpu_seconds();
  double prep_cpu = 0.0;
  try {
    sim.prepare();
    prep_cpu = cpu_seconds() - c_prep;
    if (!save_prepared.empty()) sim.save_checkpoint(save_prepared);
    for (int c = 0; c < cycles; ++c) {
      const double c0 = cpu_seconds();
      const auto w0 = std::chrono::steady_clock::now();
      sim.run_cycle();
      const double cpu = cpu_seconds() - c0;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      const CycleRecord& r = sim.cycles().back();
      std::fprintf(cyc, "%d,%.10e,%.10e,%.8e,%.8g,%.8g,%.8e,%.6g,%.6g,%.6g,%.8g,%.6g,%.4f,%.4f\n", r.cycle, r.gamma_p,
                   r.rate, r.gamma_r, r.m_r, r.zeta, r.a_h, r.b_l, r.b_u, r.sliding_mean, r.phi, r.z, cpu, wall);
      std::fflush(cyc);
    }
  } catch (const RunError& e) {
    status = e.what();
    for (char& ch : status)
      if (ch == '"' || ch == '\n') ch = '\'';
  }
  std::fclose(cyc);
  std::fclose(series);
  FILE* meta = open_out(prefix + "_run.json");
  std::fprintf(meta,
               "{\"scene\": \"%s\", \"integrator\": \"%s\", \"tangential\": \"%s\", \"disks\": %d, \"dt\": %.10g, "
               "\"dt_bound\": %.10g, \"dt_fraction\": %.6g, \"t_s\": %.10g, \"t0_ts\": %g, \"steps_per_cycle\": %lld, "
               "\"prep_cpu_s\": %.3f, \"status\": \"%s\"}\n",
               scene.name.c_str(), to_string(scene.integration.integrator), to_string(scene.contact.tangential),
               scene.particles.count, ts.dt, ts.dt_bound, ts.dt / ts.dt_bound, ts.t_s, scene.loading.t0,
               ts.steps_per_cycle, prep_cpu, status.c_str());
  std::fclose(meta);
  if (status != "ok") std::fprintf(stderr, "%s: %s\n", prefix.c_str(), status.c_str());
  return status == "ok" ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ratchet-accuracy: measurements for docs/accuracy.md"};
  app.require_subcommand(1);
  std::string out, scene_arg, prefix, dist_out, from, save_prepared;
  std::vector<std::string> sets, packings;
  int cycles = 1;
  auto* impact = app.add_subcommand("impact", "two-disk impact against RK4, every integrator and step");
  impact->add_option("--out", out, "CSV to write")->required();
  auto* lens_cmd = app.add_subcommand("lens", "segment area: series vs angle formula, error and cost");
  lens_cmd->add_option("--out", out, "CSV of errors to write")->required();
  lens_cmd->add_option("--packings", packings, "packing files whose u = h/R distribution to report")->take_all();
  lens_cmd->add_option("--dist-out", dist_out, "CSV of those distributions");
  auto* cyc = app.add_subcommand("cycles", "a scene through prepare() and N cycles, CPU time per cycle");
  cyc->add_option("scene", scene_arg, "scene file or shipped name");
  cyc->add_option("--set", sets, "override a scene key")->take_all();
  cyc->add_option("--cycles", cycles, "cycles (0: prepare only)")->check(CLI::NonNegativeNumber);
  cyc->add_option("--from", from, "start from this prepared checkpoint (the scene argument is then ignored)");
  cyc->add_option("--save-prepared", save_prepared, "save a checkpoint after preparation");
  cyc->add_option("--prefix", prefix, "output prefix: PREFIX_cycles.csv, _series.csv, _run.json")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    if (impact->parsed()) return cmd_impact(out);
    if (lens_cmd->parsed()) return cmd_lens(out, packings, dist_out);
    if (scene_arg.empty() && from.empty()) throw std::runtime_error("cycles: give a scene or --from CHECKPOINT");
    return cmd_cycles(scene_arg, sets, cycles, prefix, from, save_prepared);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ratchet-accuracy: %s\n", e.what());
    return 2;
  }
}

// Radii, the loose grid, the packing file or checkpoint, the spatial order.
#include "generation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "ratchet/simulation.h"

namespace ratchet {

namespace {

// Gaussian radii from mt19937_64 (fully specified by the standard) through
// Box-Muller of our own: std::normal_distribution differs between libraries.
std::vector<double> generate_radii(const ParticleParams& p) {
  std::mt19937_64 rng(p.seed);
  auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); };
  std::vector<double> r;
  r.reserve(p.count);
  while (static_cast<int>(r.size()) < p.count) {
    const double u1 = uniform(), u2 = uniform();
    const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    const double rel = 1.0 + p.radius_sd * g;
    if (rel >= p.radius_min && rel <= p.radius_max) r.push_back(rel * p.radius_mean);
  }
  return r;
}

std::uint64_t bounded(std::mt19937_64& rng, std::uint64_t n) {  // unbiased, in [0, n)
  const std::uint64_t limit = ~0ull - (~0ull % n);
  std::uint64_t v;
  do v = rng();
  while (v >= limit);
  return v % n;
}

// Disks on random sites of a square grid, no overlaps, at roughly the scene's
// initial solid fraction.
Packing loose_packing(const ParticleParams& p) {
  Packing k;
  k.r = generate_radii(p);
  const int n = p.count;
  const double area = std::accumulate(k.r.begin(), k.r.end(), 0.0, [](double s, double r) { return s + M_PI * r * r; });
  const double rmax = *std::max_element(k.r.begin(), k.r.end());
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double spacing = std::max(std::sqrt(area / p.initial_solid_fraction) / side, 2.0 * rmax * 1.001);
  k.w = k.h = side * spacing;
  std::vector<int> sites(static_cast<std::size_t>(side) * side);
  std::iota(sites.begin(), sites.end(), 0);
  std::mt19937_64 rng(p.seed ^ 0x9e3779b97f4a7c15ull);
  for (std::size_t a = sites.size() - 1; a > 0; --a) std::swap(sites[a], sites[bounded(rng, a + 1)]);
  for (int i = 0; i < n; ++i) {
    k.x.push_back((sites[i] % side + 0.5) * spacing);
    k.y.push_back((sites[i] / side + 0.5) * spacing);
  }
  return k;
}

}  // namespace

Packing initial_packing(const ParticleParams& p) {
  if (p.packing.empty()) return loose_packing(p);
  Packing k;
  if (is_checkpoint(p.packing)) {
    Simulation s = Simulation::load_checkpoint(p.packing);
    const Snapshot snap = s.snapshot(false);
    k.x = snap.x, k.y = snap.y, k.r = snap.r, k.w = snap.box_w, k.h = snap.box_h;
  } else {
    const PackingFile f = read_packing(p.packing);
    k.x = f.x, k.y = f.y, k.r = f.r, k.w = f.box_w, k.h = f.box_h;
  }
  if (static_cast<int>(k.r.size()) != p.count) {
    throw std::invalid_argument("particles.packing '" + p.packing + "' holds " + std::to_string(k.r.size()) +
                                " disks but particles.count = " + std::to_string(p.count) +
                                ": set particles.count to " + std::to_string(k.r.size()));
  }
  return k;
}

std::vector<int> spatial_order(const Packing& k) {
  const double scale = 65536.0 / std::max(k.w, k.h);
  auto cell = [&](double v) -> std::uint32_t {
    const double c = std::floor(v * scale);
    if (!(c > 0.0)) return 0;  // also NaN (cannot come from a packing; never out of range)
    return c >= 65535.0 ? 65535u : static_cast<std::uint32_t>(c);
  };
  auto spread = [](std::uint32_t v) -> std::uint64_t {  // bit b to bit 2b
    std::uint64_t u = v;
    u = (u | (u << 8)) & 0x00ff00ffull;
    u = (u | (u << 4)) & 0x0f0f0f0full;
    u = (u | (u << 2)) & 0x33333333ull;
    u = (u | (u << 1)) & 0x55555555ull;
    return u;
  };
  const std::size_t n = k.r.size();
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) key[i] = spread(cell(k.x[i])) | (spread(cell(k.y[i])) << 1);
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  return order;
}

}  // namespace ratchet

#include "ratchet/draw/series_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace ratchet::draw {

// A series.csv written by `ratchet run`: columns found by their header names.
std::vector<SeriesSample> read_series_csv(const std::string& path, double t_max) {
  std::vector<SeriesSample> out;
  std::ifstream f(path);
  std::string line;
  if (!f || !std::getline(f, line)) return out;
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cols.push_back(c);
  }
  auto field = [](SeriesSample& s, const std::string& name) -> double* {
    if (name == "t") return &s.t;
    if (name == "sigma1") return &s.sigma1;
    if (name == "sigma2") return &s.sigma2;
    if (name == "sigma1_wall") return &s.sigma1_wall;
    if (name == "sigma2_wall") return &s.sigma2_wall;
    if (name == "eps1") return &s.eps1;
    if (name == "eps2") return &s.eps2;
    if (name == "gamma") return &s.gamma;
    if (name == "q") return &s.q;
    if (name == "sliding") return &s.sliding;
    if (name == "kinetic") return &s.kinetic;
    return nullptr;
  };
  const double tol = 1e-9 * std::max(std::abs(t_max), 1e-30);
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    SeriesSample s;
    std::size_t a = 0;
    for (std::size_t k = 0; k < cols.size() && a <= line.size(); ++k) {
      const std::size_t e = std::min(line.find(',', a), line.size());
      if (double* v = field(s, cols[k])) *v = std::strtod(line.c_str() + a, nullptr);
      a = e + 1;
    }
    if (s.t > t_max + tol) break;  // rows past the checkpoint belong to a later state
    out.push_back(s);
  }
  return out;
}

}  // namespace ratchet::draw

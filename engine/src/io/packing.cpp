// Plain-text packings: an optional "box Lx Ly" line, then "x y r" per disk
// (SI units). The format of bench/lammps/run.sh and of assets/packings.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "ratchet/durable_file.h"
#include "ratchet/simulation.h"

namespace ratchet {

PackingFile read_packing(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::invalid_argument("cannot open packing file '" + path + "': " + std::strerror(errno));
  std::stringstream text;
  text << f.rdbuf();
  return read_packing_text(text.str(), path);
}

PackingFile read_packing_text(const std::string& text, const std::string& path) {
  std::istringstream f(text);
  PackingFile p;
  std::string line;
  int lineno = 0;
  double xmax = 0.0, ymax = 0.0;
  // Every writer ends its lines, so a last line without its newline is a file
  // cut off, perhaps inside a number ("0.0123" read as "0.01"): refused.
  const bool ends_with_newline = text.empty() || text.back() == '\n';
  auto rest_is_blank = [](std::istringstream& in) {
    std::string word;
    return !(in >> word) || word[0] == '#';
  };
  while (std::getline(f, line)) {
    ++lineno;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (!ends_with_newline && f.eof())
      throw std::invalid_argument(path + ":" + std::to_string(lineno) + ": the last line '" +
                                  (line.size() > 60 ? line.substr(0, 60) + "..." : line) +
                                  "' has no newline: the file looks cut off (perhaps inside a number); copy it "
                                  "again, or end the line with a newline if it is complete");
    std::istringstream in(line);
    if (line.compare(first, 3, "box") == 0) {
      std::string word;
      in >> word >> p.box_w >> p.box_h;
      if (!in || !rest_is_blank(in) || !(p.box_w > 0) || !(p.box_h > 0) || !std::isfinite(p.box_w) ||
          !std::isfinite(p.box_h))
        throw std::invalid_argument(path + ":" + std::to_string(lineno) +
                                    ": expected 'box Lx Ly' with finite Lx, Ly > 0");
      continue;
    }
    double x, y, r;
    if (!(in >> x >> y >> r) || !rest_is_blank(in) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(r))
      throw std::invalid_argument(path + ":" + std::to_string(lineno) +
                                  ": expected 'x y r' (three numbers and nothing else), got '" +
                                  (line.size() > 60 ? line.substr(0, 60) + "..." : line) + "'");
    if (!(r > 0))
      throw std::invalid_argument(path + ":" + std::to_string(lineno) + ": radius " + std::to_string(r) +
                                  " must be positive");
    p.x.push_back(x);
    p.y.push_back(y);
    p.r.push_back(r);
    xmax = std::max(xmax, x + r);
    ymax = std::max(ymax, y + r);
  }
  if (p.r.empty()) throw std::invalid_argument("packing file '" + path + "' holds no disks");
  if (p.box_w == 0.0) p.box_w = xmax, p.box_h = ymax;
  if (!(p.box_w > 0) || !(p.box_h > 0) || !std::isfinite(p.box_w) || !std::isfinite(p.box_h))
    throw std::invalid_argument("packing file '" + path + "': its disks do not span a box of positive finite size; "
                                "give one with a first line 'box Lx Ly'");
  return p;
}

void write_packing(const std::string& path, const Snapshot& s) {
  std::string text;
  char row[128];
  std::snprintf(row, sizeof row, "box %.17g %.17g\n", s.box_w, s.box_h);
  text += row;
  for (std::size_t i = 0; i < s.r.size(); ++i) {
    std::snprintf(row, sizeof row, "%.17g %.17g %.17g\n", s.x[i], s.y[i], s.r[i]);
    text += row;
  }
  write_file_durably(path, text, "packing");
}

}  // namespace ratchet

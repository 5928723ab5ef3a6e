// VTK XML PolyData writers, binary (raw appended data) or ASCII, and the .pvd
// collection. The format: "VTK File Formats", section "XML File Formats"
// (PolyData: Piece, FieldData, PointData/CellData, Points, Verts, Lines with
// connectivity + offsets arrays; AppendedData; the ParaView Data collection).
#include "ratchet/vtk.h"

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ratchet {
namespace {

// Output to path + ".tmp", renamed onto path by commit(): readers (ParaView
// watching a directory, a resumed run) see the old file or the whole new one.
// Without commit() (an exception on the way) the temporary is removed.
class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path)
      : path_(path), tmp_(path + ".tmp"), file_(std::fopen(tmp_.c_str(), "wb")) {
    if (!file_) fail("cannot create " + tmp_);
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (file_) {
      std::fclose(file_);
      std::remove(tmp_.c_str());
    }
  }

  AtomicFile& operator<<(std::string_view text) {
    buffer_ += text;
    if (buffer_.size() >= kFlushSize) flush();
    return *this;
  }
  // Doubles with max_digits10 significant digits read back bit for bit;
  // to_chars also ignores the C locale (no "0,5" under a German LC_NUMERIC).
  AtomicFile& operator<<(double v) {
    char digits[64];
    const auto end = std::to_chars(digits, digits + sizeof digits, v, std::chars_format::general,
                                   std::numeric_limits<double>::max_digits10)
                         .ptr;
    return *this << std::string_view(digits, static_cast<std::size_t>(end - digits));
  }
  AtomicFile& operator<<(std::int64_t v) {
    char digits[32];
    const auto end = std::to_chars(digits, digits + sizeof digits, v).ptr;
    return *this << std::string_view(digits, static_cast<std::size_t>(end - digits));
  }

  void commit() {
    flush();
    std::FILE* file = file_;
    file_ = nullptr;
    if (std::fclose(file) != 0) fail_and_remove("cannot write " + tmp_);
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) fail_and_remove("cannot rename " + tmp_ + " to " + path_);
  }

 private:
  static constexpr std::size_t kFlushSize = 1 << 16;

  void flush() {
    if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) fail("cannot write " + tmp_);
    buffer_.clear();
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("VTK file " + path_ + ": " + what + ": " + std::strerror(errno));
  }
  [[noreturn]] void fail_and_remove(const std::string& what) const {
    const int error = errno;  // std::remove may overwrite it
    std::remove(tmp_.c_str());
    errno = error;
    fail(what);
  }

  std::string path_, tmp_;
  std::FILE* file_;
  std::string buffer_;
};

// ------------------------------------------------------- snapshot sanity

void require_size(const char* name, std::size_t size, std::size_t n) {
  if (size != n) {
    throw std::invalid_argument(std::string("write_vtk: snapshot array '") + name + "' has " +
                                std::to_string(size) + " entries for " + std::to_string(n) + " disks");
  }
}

void check_disk_arrays(const Snapshot& s) {
  const std::size_t n = s.x.size();
  require_size("y", s.y.size(), n);
  require_size("r", s.r.size(), n);
  require_size("phi", s.phi.size(), n);
  require_size("vx", s.vx.size(), n);
  require_size("vy", s.vy.size(), n);
  require_size("omega", s.omega.size(), n);
  require_size("z", s.z.size(), n);
  if (!s.dx.empty() || !s.dy.empty()) {  // the displacement field is optional, but then complete
    require_size("dx", s.dx.size(), n);
    require_size("dy", s.dy.size(), n);
  }
}

void check_contacts(const Snapshot& s) {
  require_size("y", s.y.size(), s.x.size());
  const auto n = static_cast<std::int64_t>(s.x.size());
  for (const auto& c : s.contacts) {
    if (c.i < 0 || c.i >= n || c.j >= n) {
      throw std::invalid_argument("write_vtk: contact (" + std::to_string(c.i) + ", " + std::to_string(c.j) +
                                  ") refers to a disk outside [0, " + std::to_string(n) + ")");
    }
  }
}

// ----------------------------------------------------------------- XML

// One .vtp file being written: the XML, and in binary mode the bytes of the
// arrays, which go after it in one raw AppendedData block (each array a UInt64
// byte count, then its values in the machine's order, which is declared).
class VtpWriter {
 public:
  VtpWriter(AtomicFile& out, VtkEncoding encoding) : out_(out), binary_(encoding == VtkEncoding::binary) {}

  // value(k, c) gives component c of tuple k. `type` is Float64, Int64 or Int32.
  template <class Value>
  void data_array(const char* type, const char* name, int components, std::size_t tuples, Value value,
                  const char* indent = "        ") {
    out_ << indent << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
         << std::int64_t{components} << "\" NumberOfTuples=\"" << static_cast<std::int64_t>(tuples) << "\"";
    const std::string_view t = type;
    if (binary_) {
      out_ << " format=\"appended\" offset=\"" << static_cast<std::int64_t>(appended_.size()) << "\"/>\n";
      const std::size_t width = t == "Int32" ? 4 : 8;
      const std::uint64_t bytes = tuples * static_cast<std::size_t>(components) * width;
      put(bytes);
      for (std::size_t k = 0; k < tuples; ++k)
        for (int c = 0; c < components; ++c) {
          if (t == "Float64") put(static_cast<double>(value(k, c)));
          else if (t == "Int64") put(static_cast<std::int64_t>(value(k, c)));
          else put(static_cast<std::int32_t>(value(k, c)));
        }
      return;
    }
    out_ << " format=\"ascii\">\n";
    for (std::size_t k = 0; k < tuples; ++k) {
      out_ << indent << " ";
      for (int c = 0; c < components; ++c) {
        if (t == "Float64") out_ << " " << static_cast<double>(value(k, c));
        else out_ << " " << static_cast<std::int64_t>(value(k, c));
      }
      out_ << "\n";
    }
    out_ << indent << "</DataArray>\n";
  }

  // FieldData: ParaView takes TimeValue as the dataset's time.
  void begin_file(const Snapshot& s, std::size_t points, std::size_t verts, std::size_t lines) {
    out_ << "<?xml version=\"1.0\"?>\n"
         << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         << "  <PolyData>\n"
         << "    <FieldData>\n";
    data_array("Float64", "TimeValue", 1, 1, [&](std::size_t, int) { return s.time; }, "      ");
    data_array("Int64", "cycle", 1, 1, [&](std::size_t, int) { return std::int64_t{s.cycle}; }, "      ");
    out_ << "    </FieldData>\n"
         << "    <Piece NumberOfPoints=\"" << static_cast<std::int64_t>(points) << "\" NumberOfVerts=\""
         << static_cast<std::int64_t>(verts) << "\" NumberOfLines=\"" << static_cast<std::int64_t>(lines)
         << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  }

  void end_file() {
    out_ << "    </Piece>\n  </PolyData>\n";
    if (binary_) {
      out_ << "  <AppendedData encoding=\"raw\">\n   _";
      out_ << std::string_view(appended_);
      out_ << "\n  </AppendedData>\n";
    }
    out_ << "</VTKFile>\n";
    out_.commit();
  }

  AtomicFile& xml() { return out_; }

 private:
  template <class T>
  void put(T v) {
    char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    appended_.append(bytes, sizeof v);
  }

  AtomicFile& out_;
  bool binary_;
  std::string appended_;
};

// The disk centres, in the plane z = 0.
void write_points(VtpWriter& out, const Snapshot& s) {
  out.xml() << "      <Points>\n";
  out.data_array("Float64", "Points", 3, s.x.size(),
                 [&](std::size_t k, int c) { return c == 0 ? s.x[k] : c == 1 ? s.y[k] : 0.0; });
  out.xml() << "      </Points>\n";
}

// A cell block (Verts, Lines): cell k is connectivity[offsets[k-1], offsets[k]).
template <class Connectivity>
void write_cells(VtpWriter& out, const char* block, std::size_t cells, int points_per_cell, Connectivity point) {
  out.xml() << "      <" << block << ">\n";
  // VTK wants connectivity as a flat one-component array.
  const auto per_cell = static_cast<std::size_t>(points_per_cell);
  out.data_array("Int64", "connectivity", 1, cells * per_cell, [&](std::size_t k, int) {
    return std::int64_t{point(k / per_cell, static_cast<int>(k % per_cell))};
  });
  out.data_array("Int64", "offsets", 1, cells,
                 [&](std::size_t k, int) { return static_cast<std::int64_t>((k + 1) * per_cell); });
  out.xml() << "      </" << block << ">\n";
}

}  // namespace

void write_vtk_disks(const Snapshot& s, const std::string& path, VtkEncoding encoding) {
  check_disk_arrays(s);
  const std::size_t n = s.x.size();
  const bool has_displacement = !s.dx.empty();

  AtomicFile file(path);
  VtpWriter out(file, encoding);
  out.begin_file(s, n, n, 0);
  out.xml() << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  out.data_array("Int64", "id", 1, n, [&](std::size_t k, int) { return static_cast<std::int64_t>(k); });
  out.data_array("Float64", "radius", 1, n, [&](std::size_t k, int) { return s.r[k]; });
  out.data_array("Float64", "velocity", 3, n,
                 [&](std::size_t k, int c) { return c == 0 ? s.vx[k] : c == 1 ? s.vy[k] : 0.0; });
  out.data_array("Float64", "omega", 1, n, [&](std::size_t k, int) { return s.omega[k]; });
  out.data_array("Float64", "phi", 1, n, [&](std::size_t k, int) { return s.phi[k]; });
  out.data_array("Int32", "coordination", 1, n, [&](std::size_t k, int) { return std::int64_t{s.z[k]}; });
  out.data_array("Float64", "displacement", 3, n, [&](std::size_t k, int c) {
    if (!has_displacement || c == 2) return 0.0;
    return c == 0 ? s.dx[k] : s.dy[k];
  });
  out.xml() << "      </PointData>\n";
  write_points(out, s);
  write_cells(out, "Verts", n, 1, [](std::size_t k, int) { return static_cast<std::int64_t>(k); });
  out.end_file();
}

void write_vtk_walls(const Snapshot& s, const std::string& path, VtkEncoding encoding) {
  // The box [0, L1] x [0, L2] as its four walls, numbered as wall contacts are
  // (SnapshotContact::j): -1 left, -2 bottom, -3 right, -4 top.
  const double w = s.box_w, h = s.box_h;
  const double corner[4][2] = {{0.0, 0.0}, {w, 0.0}, {w, h}, {0.0, h}};
  const int ends[4][2] = {{3, 0}, {0, 1}, {1, 2}, {2, 3}};  // left, bottom, right, top
  const double applied[4] = {s.sigma1, s.sigma2, s.sigma1, s.sigma2};
  const double measured[4] = {s.sigma1_wall, s.sigma2_wall, s.sigma1_wall, s.sigma2_wall};
  AtomicFile file(path);
  VtpWriter out(file, encoding);
  out.begin_file(s, 4, 0, 4);
  out.xml() << "      <CellData Scalars=\"sigma_wall\">\n";
  out.data_array("Int32", "wall", 1, 4, [](std::size_t k, int) { return -static_cast<std::int64_t>(k) - 1; });
  out.data_array("Float64", "sigma", 1, 4, [&](std::size_t k, int) { return applied[k]; });
  out.data_array("Float64", "sigma_wall", 1, 4, [&](std::size_t k, int) { return measured[k]; });
  out.xml() << "      </CellData>\n";
  out.xml() << "      <Points>\n";
  out.data_array("Float64", "Points", 3, 4, [&](std::size_t k, int c) { return c < 2 ? corner[k][c] : 0.0; });
  out.xml() << "      </Points>\n";
  write_cells(out, "Lines", 4, 2, [&](std::size_t k, int c) { return std::int64_t{ends[k][c]}; });
  out.end_file();
}

void write_vtk_contacts(const Snapshot& s, const std::string& path, VtkEncoding encoding) {
  check_contacts(s);
  // Wall contacts (j < 0) have no second centre to draw a line to.
  std::vector<const SnapshotContact*> pairs;
  for (const auto& c : s.contacts)
    if (c.j >= 0) pairs.push_back(&c);
  const std::size_t m = pairs.size();

  AtomicFile file(path);
  VtpWriter out(file, encoding);
  out.begin_file(s, s.x.size(), 0, m);
  out.xml() << "      <PointData>\n";
  out.data_array("Int64", "id", 1, s.x.size(), [&](std::size_t k, int) { return static_cast<std::int64_t>(k); });
  out.xml() << "      </PointData>\n";
  out.xml() << "      <CellData Scalars=\"fn\" Vectors=\"force\">\n";
  out.data_array("Float64", "fn", 1, m, [&](std::size_t k, int) { return pairs[k]->fn; });
  out.data_array("Float64", "ft", 1, m, [&](std::size_t k, int) { return pairs[k]->ft; });
  out.data_array("Int32", "sliding", 1, m,
                 [&](std::size_t k, int) { return std::int64_t{pairs[k]->sliding ? 1 : 0}; });
  out.data_array("Float64", "force", 3, m, [&](std::size_t k, int c) {
    const SnapshotContact& p = *pairs[k];
    // n points from j to i, t = (-n_y, n_x): fn n + ft t is the force on disk i.
    if (c == 0) return p.fn * p.nx - p.ft * p.ny;
    if (c == 1) return p.fn * p.ny + p.ft * p.nx;
    return 0.0;
  });
  out.xml() << "      </CellData>\n";
  write_points(out, s);
  write_cells(out, "Lines", m, 2,
              [&](std::size_t k, int c) { return std::int64_t{c == 0 ? pairs[k]->i : pairs[k]->j}; });
  out.end_file();
}

std::vector<std::string> vtk_collection_files(const std::string& pvd_path) {
  std::vector<std::string> files;
  std::ifstream in(pvd_path);
  for (std::string line; std::getline(in, line);) {
    const auto f = line.find(" file=\"");
    if (line.find("<DataSet ") != std::string::npos && f != std::string::npos)
      files.push_back(line.substr(f + 7, line.find('"', f + 7) - f - 7));
  }
  return files;
}

std::vector<std::string> update_vtk_collection(const std::string& pvd_path, int cycle, double time,
                                               const std::vector<std::string>& files) {
  // Our own lines, one DataSet per line: entries of later cycles (a run
  // resumed from an earlier checkpoint writes them again) are dropped.
  std::vector<std::pair<int, std::string>> kept;
  if (std::ifstream in(pvd_path); in) {
    for (std::string line; std::getline(in, line);) {
      const auto at = line.find("<DataSet ");
      const auto c = line.find(" cycle=\"");
      if (at == std::string::npos || c == std::string::npos) continue;
      const int line_cycle = std::atoi(line.c_str() + c + 8);
      if (line_cycle < cycle) kept.emplace_back(line_cycle, line);
    }
  }
  char t[64];
  const auto end = std::to_chars(t, t + sizeof t, time).ptr;  // the shortest text that reads back exactly
  const std::string timestep(t, end);
  for (std::size_t part = 0; part < files.size(); ++part) {
    const std::string file = files[part];
    const std::string name = file.substr(0, file.find('_'));
    kept.emplace_back(cycle, "    <DataSet timestep=\"" + timestep + "\" cycle=\"" + std::to_string(cycle) +
                                 "\" part=\"" + std::to_string(part) + "\" name=\"" + name + "\" file=\"" + file +
                                 "\"/>");
  }
  {
    AtomicFile out(pvd_path);
    out << "<?xml version=\"1.0\"?>\n"
      << "<!-- timestep: s since the start of cyclic loading; cycle: completed loading cycles -->\n"
        << "<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const auto& entry : kept) out << entry.second << "\n";
    out << "  </Collection>\n</VTKFile>\n";
    out.commit();
  }
  return vtk_collection_files(pvd_path);
}

}  // namespace ratchet

// VTK XML PolyData writers (ASCII). The format: "VTK File Formats", section
// "XML File Formats" (PolyData: Piece, PointData/CellData, Points, Verts, Lines
// with connectivity + offsets arrays).
#include "ratchet/vtk.h"

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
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

// value(k, c) gives component c of tuple k.
template <class Value>
void data_array(AtomicFile& out, const char* type, const char* name, int components, std::size_t tuples,
                Value value) {
  out << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\""
      << std::int64_t{components} << "\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < tuples; ++k) {
    out << "         ";
    for (int c = 0; c < components; ++c) out << " " << value(k, c);
    out << "\n";
  }
  out << "        </DataArray>\n";
}

void begin_file(AtomicFile& out, std::size_t points, std::size_t verts, std::size_t lines) {
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <PolyData>\n"
      << "    <Piece NumberOfPoints=\"" << static_cast<std::int64_t>(points) << "\" NumberOfVerts=\""
      << static_cast<std::int64_t>(verts) << "\" NumberOfLines=\"" << static_cast<std::int64_t>(lines)
      << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
}

void end_file(AtomicFile& out) { out << "    </Piece>\n  </PolyData>\n</VTKFile>\n"; }

// The disk centres, in the plane z = 0.
void write_points(AtomicFile& out, const Snapshot& s) {
  out << "      <Points>\n";
  data_array(out, "Float64", "Points", 3, s.x.size(),
             [&](std::size_t k, int c) { return c == 0 ? s.x[k] : c == 1 ? s.y[k] : 0.0; });
  out << "      </Points>\n";
}

// A cell block (Verts, Lines): cell k is connectivity[offsets[k-1], offsets[k]).
template <class Connectivity>
void write_cells(AtomicFile& out, const char* block, std::size_t cells, int points_per_cell,
                 Connectivity point) {
  out << "      <" << block << ">\n";
  // VTK wants connectivity as a flat one-component array.
  const auto per_cell = static_cast<std::size_t>(points_per_cell);
  data_array(out, "Int64", "connectivity", 1, cells * per_cell, [&](std::size_t k, int) {
    return std::int64_t{point(k / per_cell, static_cast<int>(k % per_cell))};
  });
  data_array(out, "Int64", "offsets", 1, cells,
             [&](std::size_t k, int) { return static_cast<std::int64_t>((k + 1) * per_cell); });
  out << "      </" << block << ">\n";
}

}  // namespace

void write_vtk_disks(const Snapshot& s, const std::string& path) {
  check_disk_arrays(s);
  const std::size_t n = s.x.size();
  const bool has_displacement = !s.dx.empty();

  AtomicFile out(path);
  begin_file(out, n, n, 0);
  out << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  data_array(out, "Float64", "radius", 1, n, [&](std::size_t k, int) { return s.r[k]; });
  data_array(out, "Float64", "velocity", 3, n,
             [&](std::size_t k, int c) { return c == 0 ? s.vx[k] : c == 1 ? s.vy[k] : 0.0; });
  data_array(out, "Float64", "omega", 1, n, [&](std::size_t k, int) { return s.omega[k]; });
  data_array(out, "Float64", "phi", 1, n, [&](std::size_t k, int) { return s.phi[k]; });
  data_array(out, "Int32", "coordination", 1, n, [&](std::size_t k, int) { return std::int64_t{s.z[k]}; });
  data_array(out, "Float64", "displacement", 3, n, [&](std::size_t k, int c) {
    if (!has_displacement || c == 2) return 0.0;
    return c == 0 ? s.dx[k] : s.dy[k];
  });
  out << "      </PointData>\n";
  write_points(out, s);
  write_cells(out, "Verts", n, 1, [](std::size_t k, int) { return static_cast<std::int64_t>(k); });
  end_file(out);
  out.commit();
}

void write_vtk_contacts(const Snapshot& s, const std::string& path) {
  check_contacts(s);
  // Wall contacts (j < 0) have no second centre to draw a line to.
  std::vector<const SnapshotContact*> pairs;
  for (const auto& c : s.contacts)
    if (c.j >= 0) pairs.push_back(&c);
  const std::size_t m = pairs.size();

  AtomicFile out(path);
  begin_file(out, s.x.size(), 0, m);
  out << "      <CellData Scalars=\"fn\" Vectors=\"force\">\n";
  data_array(out, "Float64", "fn", 1, m, [&](std::size_t k, int) { return pairs[k]->fn; });
  data_array(out, "Float64", "ft", 1, m, [&](std::size_t k, int) { return pairs[k]->ft; });
  data_array(out, "Int32", "sliding", 1, m,
             [&](std::size_t k, int) { return std::int64_t{pairs[k]->sliding ? 1 : 0}; });
  data_array(out, "Float64", "force", 3, m, [&](std::size_t k, int c) {
    const SnapshotContact& p = *pairs[k];
    // n points from j to i, t = (-n_y, n_x): fn n + ft t is the force on disk i.
    if (c == 0) return p.fn * p.nx - p.ft * p.ny;
    if (c == 1) return p.fn * p.ny + p.ft * p.nx;
    return 0.0;
  });
  out << "      </CellData>\n";
  write_points(out, s);
  write_cells(out, "Lines", m, 2,
              [&](std::size_t k, int c) { return std::int64_t{c == 0 ? pairs[k]->i : pairs[k]->j}; });
  end_file(out);
  out.commit();
}

}  // namespace ratchet

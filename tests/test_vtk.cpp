// VTK writers (vtk.h): files are read back by VTK itself (python3-vtk9) and
// compared with the snapshot they were written from.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "ratchet/snapshot.h"
#include "ratchet/vtk.h"

namespace fs = std::filesystem;
using ratchet::Snapshot;
using testing::HasSubstr;

namespace {

constexpr const char* kPython = "/usr/bin/python3";

// Reads the .vtp files named on the command line and prints, per file,
//   file <tag> <points> <cells> <verts> <lines>
//   array <tag> <name> <vtk type> <components> <values...>   (Points too)
//   cell <tag> <point ids...>
// with repr() floats, which read back exactly.
constexpr const char* kReader = R"PY(
import sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

def dump(tag, path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutput()
    print("file", tag, data.GetNumberOfPoints(), data.GetNumberOfCells(),
          data.GetNumberOfVerts(), data.GetNumberOfLines())
    values = [repr(c) for i in range(data.GetNumberOfPoints()) for c in data.GetPoint(i)]
    print("array", tag, "Points", "double", 3, *values)
    for attributes in (data.GetPointData(), data.GetCellData(), data.GetFieldData()):
        for a in range(attributes.GetNumberOfArrays()):
            array = attributes.GetArray(a)
            n = array.GetNumberOfComponents()
            values = [repr(array.GetComponent(t, c)) for t in range(array.GetNumberOfTuples()) for c in range(n)]
            print("array", tag, array.GetName(), array.GetDataTypeAsString().replace(" ", "_"), n, *values)
    for c in range(data.GetNumberOfCells()):
        ids = data.GetCell(c).GetPointIds()
        print("cell", tag, *[ids.GetId(k) for k in range(ids.GetNumberOfIds())])

for arg in sys.argv[1:]:
    tag, path = arg.split("=", 1)
    dump(tag, path)
)PY";

bool python_has_vtk() {
  const std::string probe =
      std::string(kPython) + " -c 'from vtkmodules.vtkIOXML import vtkXMLPolyDataReader' >/dev/null 2>&1";
  return std::system(probe.c_str()) == 0;
}

struct Array {
  std::string type;
  int components = 0;
  std::vector<double> values;
};

// What VTK read from one file.
struct VtkFile {
  long points = -1, cells = -1, verts = -1, lines = -1;
  std::map<std::string, Array> arrays;
  std::vector<std::vector<long>> cell_points;
};

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "ratchet_vtk_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

std::string run(const std::string& command) {
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed: " + command);
  std::string output;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = pclose(pipe);
  if (status != 0) throw std::runtime_error("command failed (" + std::to_string(status) + "): " + command + "\n" + output);
  return output;
}

// Runs the reader on {tag: path} and parses what it printed.
std::map<std::string, VtkFile> read_with_vtk(const TempDir& dir, const std::map<std::string, fs::path>& files) {
  const fs::path script = dir / "read_vtp.py";
  std::ofstream(script) << kReader;
  std::string command = std::string(kPython) + " " + script.string();
  for (const auto& [tag, path] : files) command += " '" + tag + "=" + path.string() + "'";
  const std::string output = run(command + " 2>&1");

  std::map<std::string, VtkFile> result;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream in(line);
    std::string kind, tag;
    in >> kind >> tag;
    VtkFile& file = result[tag];
    if (kind == "file") {
      in >> file.points >> file.cells >> file.verts >> file.lines;
    } else if (kind == "array") {
      std::string name;
      Array array;
      in >> name >> array.type >> array.components;
      for (std::string v; in >> v;) array.values.push_back(std::stod(v));
      file.arrays[name] = array;
    } else if (kind == "cell") {
      std::vector<long> ids;
      for (long id; in >> id;) ids.push_back(id);
      file.cell_points.push_back(ids);
    } else {
      ADD_FAILURE() << "unexpected reader output: " << line << "\nfull output:\n" << output;
    }
  }
  return result;
}

// 3 disks; contacts 0-1 (sticking), 1-2 (sliding) and one wall contact that
// the contact file must leave out. Values are awkward on purpose.
Snapshot make_snapshot() {
  Snapshot s;
  s.x = {0.1 + 0.2, 0.0314159265358979, 1.0 / 3.0};
  s.y = {0.01, 2.0 / 7.0, 1e-17};
  s.r = {0.011, 0.0095, 1.0 / 97.0};
  s.phi = {0.0, -3.5, 1e10};
  s.vx = {1e-9, -2.5e-3, 0.0};
  s.vy = {-1e-300, 4.0, 1.0 / 3.0};
  s.omega = {12.0, -0.7, 5e-5};
  s.z = {2, 3, 1};
  s.dx = {1e-6, -2e-6, 3e-6};
  s.dy = {-4e-6, 5e-6, -6e-6};
  ratchet::SnapshotContact a;
  a.i = 1, a.j = 0, a.fn = 123.456, a.ft = -7.89, a.nx = 0.6, a.ny = 0.8, a.sliding = false;
  ratchet::SnapshotContact wall;
  wall.i = 2, wall.j = -2, wall.fn = 1.0, wall.nx = 0.0, wall.ny = 1.0;
  ratchet::SnapshotContact b;
  b.i = 2, b.j = 1, b.fn = 0.001, b.ft = 0.0001, b.nx = -1.0 / std::sqrt(2.0), b.ny = 1.0 / std::sqrt(2.0),
  b.sliding = true;
  s.contacts = {a, wall, b};
  s.time = 12.375e-3;
  s.cycle = 7;
  s.box_w = 0.41;
  s.box_h = 0.53;
  s.sigma1 = 1200.0, s.sigma2 = 1440.5, s.sigma1_wall = 1199.25, s.sigma2_wall = 1441.0;
  return s;
}

constexpr ratchet::VtkEncoding kEncodings[] = {ratchet::VtkEncoding::binary, ratchet::VtkEncoding::ascii};
const char* name_of(ratchet::VtkEncoding e) { return e == ratchet::VtkEncoding::binary ? "binary" : "ascii"; }

void expect_close(const std::vector<double>& actual, const std::vector<double>& expected, const std::string& what) {
  ASSERT_EQ(actual.size(), expected.size()) << what;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_LE(std::abs(actual[k] - expected[k]), 1e-12 * std::abs(expected[k])) << what << "[" << k << "]";
  }
}

// Interleaves 2D components into VTK's 3-component tuples with z = 0.
std::vector<double> xyz(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out;
  for (std::size_t k = 0; k < a.size(); ++k) out.insert(out.end(), {a[k], b[k], 0.0});
  return out;
}

std::vector<double> as_doubles(const std::vector<int>& v) { return {v.begin(), v.end()}; }

const Array& array_of(const VtkFile& file, const std::string& name) {
  static const Array missing;
  const auto it = file.arrays.find(name);
  if (it == file.arrays.end()) {
    ADD_FAILURE() << "no array '" << name << "'";
    return missing;
  }
  return it->second;
}

#define SKIP_WITHOUT_VTK()                                                                              \
  if (!python_has_vtk())                                                                                \
  GTEST_SKIP() << kPython << " cannot import vtk (apt install python3-vtk9): the read-back check needs it"

}  // namespace

TEST(Vtk, DisksReadBackByVtk) {
  SKIP_WITHOUT_VTK();
  for (const auto encoding : kEncodings) {
    SCOPED_TRACE(name_of(encoding));
    TempDir dir;
    const Snapshot s = make_snapshot();
    ratchet::write_vtk_disks(s, (dir / "disks.vtp").string(), encoding);
    const VtkFile f = read_with_vtk(dir, {{"disks", dir / "disks.vtp"}})["disks"];

    EXPECT_EQ(f.points, 3);
    EXPECT_EQ(f.verts, 3);
    EXPECT_EQ(f.lines, 0);
    EXPECT_EQ(f.cell_points, (std::vector<std::vector<long>>{{0}, {1}, {2}}));
    expect_close(array_of(f, "Points").values, xyz(s.x, s.y), "Points");
    expect_close(array_of(f, "radius").values, s.r, "radius");
    expect_close(array_of(f, "velocity").values, xyz(s.vx, s.vy), "velocity");
    expect_close(array_of(f, "omega").values, s.omega, "omega");
    expect_close(array_of(f, "phi").values, s.phi, "phi");
    expect_close(array_of(f, "displacement").values, xyz(s.dx, s.dy), "displacement");
    EXPECT_EQ(array_of(f, "coordination").values, as_doubles(s.z));
    EXPECT_EQ(array_of(f, "radius").type, "double");
    EXPECT_EQ(array_of(f, "coordination").type, "int");
    EXPECT_EQ(array_of(f, "velocity").components, 3);
    EXPECT_EQ(array_of(f, "id").values, (std::vector<double>{0, 1, 2}));
    EXPECT_EQ(array_of(f, "TimeValue").values, (std::vector<double>{s.time}));
    EXPECT_EQ(array_of(f, "cycle").values, (std::vector<double>{7}));
  }
}

TEST(Vtk, BinaryIsAppendedRawAndAsciiIsText) {
  TempDir dir;
  const Snapshot s = make_snapshot();
  ratchet::write_vtk_disks(s, (dir / "b.vtp").string());  // the default
  ratchet::write_vtk_disks(s, (dir / "a.vtp").string(), ratchet::VtkEncoding::ascii);
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string b = slurp(dir / "b.vtp"), a = slurp(dir / "a.vtp");
  EXPECT_THAT(b, HasSubstr("<AppendedData encoding=\"raw\">"));
  EXPECT_EQ(b.find("format=\"ascii\""), std::string::npos);
  EXPECT_EQ(a.find("AppendedData"), std::string::npos);
  EXPECT_THAT(a, HasSubstr("format=\"ascii\""));
}

TEST(Vtk, WallsReadBackByVtk) {
  SKIP_WITHOUT_VTK();
  for (const auto encoding : kEncodings) {
    SCOPED_TRACE(name_of(encoding));
    TempDir dir;
    const Snapshot s = make_snapshot();
    ratchet::write_vtk_walls(s, (dir / "walls.vtp").string(), encoding);
    const VtkFile f = read_with_vtk(dir, {{"walls", dir / "walls.vtp"}})["walls"];
    EXPECT_EQ(f.points, 4);
    EXPECT_EQ(f.lines, 4);
    const double w = s.box_w, h = s.box_h;
    expect_close(array_of(f, "Points").values, {0, 0, 0, w, 0, 0, w, h, 0, 0, h, 0}, "Points");
    // left (x = 0), bottom (y = 0), right (x = L1), top (y = L2)
    EXPECT_EQ(f.cell_points, (std::vector<std::vector<long>>{{3, 0}, {0, 1}, {1, 2}, {2, 3}}));
    EXPECT_EQ(array_of(f, "wall").values, (std::vector<double>{-1, -2, -3, -4}));
    expect_close(array_of(f, "sigma").values, {s.sigma1, s.sigma2, s.sigma1, s.sigma2}, "sigma");
    expect_close(array_of(f, "sigma_wall").values, {s.sigma1_wall, s.sigma2_wall, s.sigma1_wall, s.sigma2_wall},
                 "sigma_wall");
    EXPECT_EQ(array_of(f, "TimeValue").values, (std::vector<double>{s.time}));
  }
}

TEST(Vtk, CollectionListsEachCycleOnceAtItsTime) {
  TempDir dir;
  const std::string pvd = (dir / "run.pvd").string();
  ratchet::update_vtk_collection(pvd, 1, 0.5, {"disks_000001.vtp", "walls_000001.vtp"});
  ratchet::update_vtk_collection(pvd, 2, 1.0, {"disks_000002.vtp", "walls_000002.vtp"});
  ratchet::update_vtk_collection(pvd, 3, 1.5, {"disks_000003.vtp", "walls_000003.vtp"});
  // A resume from cycle 1's checkpoint writes cycle 2 again: cycle 3 goes too.
  const auto files = ratchet::update_vtk_collection(pvd, 2, 1.0000001, {"disks_000002.vtp", "walls_000002.vtp"});
  EXPECT_EQ(files, (std::vector<std::string>{"disks_000001.vtp", "walls_000001.vtp", "disks_000002.vtp",
                                             "walls_000002.vtp"}));
  EXPECT_EQ(ratchet::vtk_collection_files(pvd), files);
  std::ifstream in(pvd);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_THAT(text, HasSubstr("<DataSet timestep=\"1.0000001\" cycle=\"2\" part=\"0\" name=\"disks\" "
                              "file=\"disks_000002.vtp\"/>"));
  EXPECT_THAT(text, HasSubstr("part=\"1\" name=\"walls\" file=\"walls_000001.vtp\""));
  EXPECT_EQ(text.find("cycle=\"3\""), std::string::npos);
  EXPECT_EQ(text.find("timestep=\"1\" "), std::string::npos);  // cycle 2's first entry was replaced
}

TEST(Vtk, DisplacementIsZeroWithoutField) {
  SKIP_WITHOUT_VTK();
  TempDir dir;
  Snapshot s = make_snapshot();
  s.dx.clear();
  s.dy.clear();
  ratchet::write_vtk_disks(s, (dir / "disks.vtp").string());
  const VtkFile f = read_with_vtk(dir, {{"disks", dir / "disks.vtp"}})["disks"];
  EXPECT_EQ(array_of(f, "displacement").values, std::vector<double>(9, 0.0));
}

TEST(Vtk, ContactsReadBackByVtk) {
  SKIP_WITHOUT_VTK();
  for (const auto encoding : kEncodings) {
    SCOPED_TRACE(name_of(encoding));
    TempDir dir;
    const Snapshot s = make_snapshot();
    ratchet::write_vtk_contacts(s, (dir / "contacts.vtp").string(), encoding);
    const VtkFile f = read_with_vtk(dir, {{"contacts", dir / "contacts.vtp"}})["contacts"];

    const auto& a = s.contacts[0];
    const auto& b = s.contacts[2];
    EXPECT_EQ(f.points, 3);
    EXPECT_EQ(f.lines, 2);  // the wall contact is left out
    EXPECT_EQ(f.cells, 2);
    EXPECT_EQ(f.cell_points, (std::vector<std::vector<long>>{{1, 0}, {2, 1}}));
    expect_close(array_of(f, "Points").values, xyz(s.x, s.y), "Points");
    expect_close(array_of(f, "fn").values, {a.fn, b.fn}, "fn");
    expect_close(array_of(f, "ft").values, {a.ft, b.ft}, "ft");
    EXPECT_EQ(array_of(f, "sliding").values, (std::vector<double>{0, 1}));
    EXPECT_EQ(array_of(f, "sliding").type, "int");
    // force = fn n + ft t, t = (-ny, nx)
    expect_close(array_of(f, "force").values,
                 {a.fn * a.nx - a.ft * a.ny, a.fn * a.ny + a.ft * a.nx, 0.0, b.fn * b.nx - b.ft * b.ny,
                  b.fn * b.ny + b.ft * b.nx, 0.0},
                 "force");
    EXPECT_EQ(array_of(f, "id").values, (std::vector<double>{0, 1, 2}));
    EXPECT_EQ(array_of(f, "cycle").values, (std::vector<double>{7}));
  }
}

TEST(Vtk, EmptySnapshotReadsBack) {
  SKIP_WITHOUT_VTK();
  TempDir dir;
  const Snapshot s;
  ratchet::write_vtk_disks(s, (dir / "disks.vtp").string());
  ratchet::write_vtk_contacts(s, (dir / "contacts.vtp").string());
  auto files = read_with_vtk(dir, {{"disks", dir / "disks.vtp"}, {"contacts", dir / "contacts.vtp"}});
  EXPECT_EQ(files["disks"].points, 0);
  EXPECT_EQ(files["contacts"].lines, 0);
}

TEST(Vtk, WritesAtomically) {
  TempDir dir;
  const fs::path path = dir / "disks.vtp";
  std::ofstream(path) << "old";
  ratchet::write_vtk_disks(make_snapshot(), path.string());
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  std::ifstream in(path);
  std::string first_line;
  std::getline(in, first_line);
  EXPECT_EQ(first_line, "<?xml version=\"1.0\"?>");
}

TEST(Vtk, UnwritablePathThrowsWithPathAndReason) {
  const std::string path = "/nonexistent/dir/disks.vtp";
  try {
    ratchet::write_vtk_contacts(make_snapshot(), path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("No such file or directory"));
  }
}

TEST(Vtk, InconsistentSnapshotIsRefused) {
  TempDir dir;
  Snapshot s = make_snapshot();
  s.omega.pop_back();
  EXPECT_THROW(ratchet::write_vtk_disks(s, (dir / "d.vtp").string()), std::invalid_argument);
  s = make_snapshot();
  s.contacts[0].j = 3;
  EXPECT_THROW(ratchet::write_vtk_contacts(s, (dir / "c.vtp").string()), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "d.vtp"));
}

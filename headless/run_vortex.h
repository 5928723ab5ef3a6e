// The vortex cells of a run (output.fields): per cycle fields/cells_NNNNNN.csv
// (the cells with their tracking ids), a row of vortex.csv (counts, sizes,
// ages, the box), vortex_lives.csv (one row per cell that has ended), and
// persistence.csv (the cycle-to-cycle correlations of the non-affine field
// and of the vorticity at lags 1..K). The rattlers of each cycle are left out
// of all of it (ratchet/rattlers.h). The tracker and the correlations survive
// resume: the checkpoint meta holds the next id and the CSV sizes, the live
// cells are read back from the checkpoint cycle's file, and the last K
// cycles' fields are found again from their displacement files.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ratchet/simulation.h"
#include "ratchet/vortex.h"

namespace ratchet {

class RunVortex {
 public:
  RunVortex() = default;
  RunVortex(RunVortex&&) noexcept;
  RunVortex& operator=(RunVortex&&) noexcept;
  ~RunVortex();

  void create(const std::string& dir, int lags);  // new run: empty files with headers
  // Resumed run: cut the files back to the checkpoint and rebuild the tracker.
  void reopen(const std::string& dir, const std::map<std::string, std::int64_t>& meta, int cycle, int lags);
  bool active() const { return vortex_ != nullptr; }
  void cycle(const Simulation& sim);    // after a completed cycle with fields on
  // The same from a cycle's saved field (`ratchet vortex` re-analyses a run):
  // disk centres at the cycle's end, their displacements over it, the box.
  // excluded: the cycle's rattlers (1 each; empty: none).
  void cycle(int cycle, const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& dx,
             const std::vector<double>& dy, double box_w, double box_h, const std::vector<std::uint8_t>& excluded);
  // Detection and tracking parameters; call before create() (a run uses the defaults).
  void set_params(const VortexParams& p, const VortexTrackParams& t) {
    params_ = p;
    tracker_ = VortexTracker(t);
  }
  void set_spacing(double spacing, double kernel) {  // m; 0: the defaults (VortexParams)
    params_.spacing = spacing;
    params_.kernel = kernel;
  }
  void add_meta(std::map<std::string, std::int64_t>& meta);
  nlohmann::json summary() const;       // counts and lifetimes for summary.json

 private:
  void flush();
  std::string dir_;
  std::FILE* vortex_ = nullptr;
  std::FILE* lives_ = nullptr;
  std::FILE* persistence_ = nullptr;
  FieldPersistence persistence_fields_;
  VortexParams params_;
  VortexTracker tracker_;
};

// Reads fields/cells_NNNNNN.csv (the report and resume use it).
std::vector<VortexCell> read_vortex_cells(const std::string& path);

// A cycle's fields/displacement_NNNNNN.csv: disk centres at the cycle's end,
// displacements over it, and its rattlers (all 0 in files without the column).
struct DisplacementField {
  std::vector<double> x, y, dx, dy;
  std::vector<std::uint8_t> rattler;
  bool has_rattlers = false;
};
DisplacementField read_displacement_field(const std::string& path);

}  // namespace ratchet

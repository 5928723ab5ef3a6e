// A run directory (`ratchet run SCENE --out DIR`): the names of its files,
// the formats of the two it appends to row by row (series.csv, cycles.csv:
// docs/outputs.md), the readers of those files, of its scene.json and of its
// summary.json, and what a SCENE|CHECKPOINT|RUN_DIR argument names. The
// CLI's run, resume, snapshot, sweep, report and vortex commands and the
// viewer go through it; the writing itself (durably, cut back on resume) is
// headless/run_output.cpp's.
#pragma once

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ratchet/records.h"
#include "ratchet/scene.h"

namespace ratchet::run_dir {

inline constexpr const char* kScene = "scene.json";
inline constexpr const char* kSeries = "series.csv";
inline constexpr const char* kCycles = "cycles.csv";
inline constexpr const char* kSummary = "summary.json";
inline constexpr const char* kCheckpoint = "checkpoint.bin";

// The header lines (with their newline) and one row of each, every value
// at 17 significant digits (doubles read back exactly).
extern const char* const kSeriesHeader;
extern const char* const kCyclesHeader;
std::string series_row(const SeriesSample& s);
std::string cycles_row(const CycleRecord& c);
// The column names of a header line (a trailing newline dropped).
std::vector<std::string> header_names(const std::string& line);

// A CSV file with a header line as columns by name.
using Columns = std::map<std::string, std::vector<double>>;
// Every column of the header present; throws std::invalid_argument naming
// the file (and the line) when it cannot be read, a cell is not a number or
// a row is short.
Columns read_columns(const std::string& path);
// For files that may be cut short or hold other runs' columns (a sweep's
// runs): a missing file gives no columns, a cell that is not a number NaN,
// a short row only its first cells.
Columns read_columns_lenient(const std::string& path);

// The rows of a series.csv up to time t_max (rows after it belong to a later
// state than a checkpoint's), columns found by their header names. Empty
// when the file is missing or unreadable.
std::vector<SeriesSample> read_series(const std::string& path, double t_max);

// The run's scene.json, parsed as a scene (ratchet/scene_io.h: its errors).
Scene read_scene(const std::string& dir);

// What a sweep reads of a run's summary.json (docs/outputs.md: the keys; the
// writer is headless/run_output.cpp). A missing key reads as the default
// below, a JSON null (a NaN written) as NaN; the groups the run may lack
// (preparation, vortex, window) are empty when absent.
struct Summary {
  std::string status;                // "finished", "interrupted", "failed: ..."
  std::optional<long long> cycles;   // cycles finished
  std::string regime;                // regime.name
  double rate = 0.0, rate_error = 0.0, gamma_r = 0.0;  // regime.*
  std::map<std::string, double> late_means;  // late_means.*, its numbers by key
  struct Preparation {
    double phi = 0.0, z = 0.0, z_nr = 0.0, rattler_fraction = 0.0;
  };
  std::optional<Preparation> preparation;
  struct Vortex {
    double mean_cells_per_cycle = 0.0, mean_lifetime = 0.0;
    long long max_lifetime = 0;
    // persistence.lags[] at lag 1 (NaN when absent or null).
    double c_nonaffine_lag1 = std::numeric_limits<double>::quiet_NaN(), c_vorticity_lag1 = std::numeric_limits<double>::quiet_NaN();
  };
  std::optional<Vortex> vortex;
  struct Window {
    long long first_cycle = 0;
    bool steady = false;
  };
  std::optional<Window> window;
  double wall_clock_s = 0.0;
  double cpu_s = 0.0;  // 0 in summaries written before it was recorded
};
// The summary.json in run directory dir; throws std::invalid_argument
// naming the file when it is missing or not such a summary.
Summary read_summary(const std::string& dir);

// What a SCENE|CHECKPOINT|RUN_DIR argument names: a run directory stands
// for its checkpoint.bin; an existing file is a scene when it reads as scene
// text, else a checkpoint; anything else is the name of a shipped scene.
// Throws std::invalid_argument for a directory without a checkpoint.bin and
// find_scene's SceneError for a name that is neither.
struct Input {
  enum class Kind { scene, checkpoint };
  Kind kind = Kind::scene;
  std::string path;  // the scene file or the checkpoint
};
Input resolve_input(const std::string& arg);

}  // namespace ratchet::run_dir

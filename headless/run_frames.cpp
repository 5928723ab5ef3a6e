#include "run_frames.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "osmesa_context.h"
#include "ratchet/run_dir.h"
#include "snapshot_cmd.h"

namespace fs = std::filesystem;

namespace ratchet {

RunFrames::RunFrames(const RunFramesOptions& o, const Scene& scene) : o_(o) {
  if (o.every < 1) throw std::invalid_argument("--snapshot-every must be 1 or more");
  if (!parse_view(o.view, view_))
    throw std::invalid_argument("--snapshot-view '" + o.view + "': expected one of " + view_names());
  params_ = default_params(view_);
  try {
    parse_size(o.size, w_, h_);
  } catch (const std::invalid_argument& e) {
    std::string m = e.what();  // parse_size names --size
    if (m.rfind("--size", 0) == 0) m = "--snapshot-size" + m.substr(6);
    throw std::invalid_argument(m);
  }
  check_view_size(view_, w_, h_, "--snapshot-size");
  const ViewNeeds need = view_needs(view_, params_);
  if (need.fields && !scene.output.fields)
    throw std::invalid_argument("--snapshot-view " + o.view +
                                " needs the per-cycle displacement field: add --set output.fields=true (for a "
                                "resume: the run must have been started with it)");
  if (need.contact_displacements && !scene.output.contact_displacements)
    throw std::invalid_argument("--snapshot-view " + o.view +
                                " needs the contact picture: add --set output.contact_displacements=true (for a "
                                "resume: the run must have been started with it)");
  try {
    renderer_ = std::make_unique<OffscreenRenderer>(w_, h_);
  } catch (const OsmesaUnavailable& e) {
    throw OsmesaUnavailable(std::string("--snapshot-every needs OSMesa to draw the frames: ") + e.what());
  }
  data_.title = scene.name;
}

RunFrames::~RunFrames() = default;

void RunFrames::begin(const std::string& dir, bool fresh, double t) {
  dir_ = (fs::path(dir) / "frames").string();
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create '" + dir_ + "': " + ec.message());
  if (fresh) {
    // Only our own file names: anything else a user put there stays.
    static const std::regex ours("(" + view_names("|") + ")_[0-9]{6}\\.png");
    for (const auto& e : fs::directory_iterator(dir_, ec))
      if (std::regex_match(e.path().filename().string(), ours)) fs::remove(e.path(), ec);
    data_.series.clear();
  } else {
    data_.series = run_dir::read_series((fs::path(dir) / run_dir::kSeries).string(), t);
  }
}

void RunFrames::sample(const SeriesSample& s) { data_.series.push_back(s); }

std::string RunFrames::pattern() const { return dir_ + "/" + to_string(view_) + "_NNNNNN.png"; }

std::string RunFrames::cycle_end(const Simulation& sim) {
  if (sim.cycle() % o_.every != 0) return "";
  const auto t0 = std::chrono::steady_clock::now();
  data_.snapshot = sim.snapshot(true);
  data_.cycles = sim.cycles();
  data_.period = sim.scene().loading.t0 * sim.scales().t_s;
  const RenderedImage img = renderer_->render(data_, view_, params_);
  char name[64];
  std::snprintf(name, sizeof name, "/%s_%06d.png", to_string(view_), sim.cycle());
  const std::string path = dir_ + name;
  write_png(path, img.width, img.height, img.rgb);
  seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ++written_;
  return path;
}

}  // namespace ratchet

// `ratchet run|resume ... --snapshot-every K [--snapshot-view V] [--snapshot-size WxH]`:
// every K finished cycles, DIR/frames/<view>_NNNNNN.png (NNNNNN: the cycle),
// drawn by the renderer of `ratchet snapshot` (snapshot_render.h) on one
// OSMesa context created when the run starts and reused for every frame.
#pragma once

#include <memory>
#include <string>

#include "ratchet/records.h"
#include "ratchet/scene.h"
#include "ratchet/simulation.h"
#include "snapshot_render.h"

namespace ratchet {

struct RunFramesOptions {
  int every = 0;                   // cycles between frames; 0: no frames
  std::string view = "dashboard";  // disks | contacts | vortex | loop | dashboard
  std::string size = "1024x1024";  // WxH, or N for NxN
};

class RunFrames {
 public:
  // Checks the view and the size against the scene (the vortex view needs
  // output.fields) and creates the OSMesa context, so that a run that cannot
  // draw its frames fails before it starts, not hours later. Throws
  // std::invalid_argument (view, size, scene) or OsmesaUnavailable.
  RunFrames(const RunFramesOptions& o, const Scene& scene);
  ~RunFrames();

  // Frames go to DIR/frames/. `fresh`: a new run, whose stale frames from an
  // earlier run in DIR (ratchet run --force) are removed. Otherwise a resume:
  // the plots' history so far is read back from DIR/series.csv up to `t`.
  void begin(const std::string& dir, bool fresh, double t);
  // Every series sample, for the plots (the same rows as series.csv).
  void sample(const SeriesSample& s);
  // At the end of each cycle: the frame when the cycle is a multiple of
  // `every`. Returns the path written, "" when none is due. Throws on a
  // rendering or write failure.
  std::string cycle_end(const Simulation& sim);

  int written() const { return written_; }
  double seconds() const { return seconds_; }  // rendering and PNG encoding, all frames
  std::string pattern() const;                 // DIR/frames/<view>_NNNNNN.png, for messages
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  RunFramesOptions o_;
  SnapshotView view_ = SnapshotView::dashboard;
  draw::DrawParams params_;
  int w_ = 0, h_ = 0;
  std::unique_ptr<OffscreenRenderer> renderer_;
  ViewData data_;
  std::string dir_;
  int written_ = 0;
  double seconds_ = 0.0;
};

}  // namespace ratchet

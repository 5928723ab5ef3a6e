// The input of the image tests: the committed small run in assets/golden/input
// (150 disks after 2 loading cycles, displacement fields on), loaded once.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "image_util.h"
#include "snapshot_cmd.h"

namespace ratchet::test {

inline std::string golden_dir() { return std::string(RATCHET_SOURCE_DIR) + "/assets/golden"; }

inline const ViewData& golden_input() {
  static const ViewData data = [] {
    SnapshotOptions o;
    o.input = golden_dir() + "/input";
    o.quiet = true;
    try {
      return load_view_data(o, ViewNeeds{true, true});
    } catch (const std::exception& e) {
      ADD_FAILURE() << "cannot load the image tests' input: " << e.what()
                    << "\n(if the checkpoint format changed: scripts/regen_goldens.sh --input)";
      return ViewData{};
    }
  }();
  return data;
}

struct GoldenEntry {
  std::string view;
  int w = 0, h = 0;
};
inline std::vector<GoldenEntry> golden_manifest() {
  std::vector<GoldenEntry> out;
  std::ifstream f(golden_dir() + "/manifest.txt");
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    GoldenEntry e;
    std::string size;
    ss >> e.view >> size;
    parse_size(size, e.w, e.h);
    out.push_back(e);
  }
  return out;
}

inline Image to_image(const RenderedImage& r) { return Image{r.width, r.height, r.rgb}; }

inline std::string out_dir() {
  std::filesystem::create_directories(RATCHET_TEST_OUT_DIR);
  return RATCHET_TEST_OUT_DIR;
}

}  // namespace ratchet::test

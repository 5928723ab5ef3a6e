// What the image tests share: RGB8 images, PNG reading (stb, whose
// implementation lives in libstb.so), comparison with tolerance, diff output.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ratchet::test {

struct Image {
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgb;  // top-down
  const std::uint8_t* at(int x, int y) const { return rgb.data() + (static_cast<std::size_t>(y) * w + x) * 3; }
};

// Empty image (w == 0) when the file cannot be read.
Image read_png(const std::string& path);

struct Diff {
  int max = 0;               // largest channel difference
  double mean = 0.0;         // mean absolute channel difference
  long over = 0;             // pixels with a channel differing by more than `threshold`
  double over_fraction = 0;  // over / pixels
  bool same_size = true;
  bool exact() const { return same_size && max == 0; }
};
Diff compare(const Image& a, const Image& b, int threshold);
// |a - b| amplified x8, for a look at what changed.
Image diff_image(const Image& a, const Image& b);

// The golden tolerance: exact on llvmpipe (bit-identical run to run, docs/building.md
// §12); a Mesa update may move antialiased edges by a level or two, so we
// accept at most 0.1 % of the pixels off by more than 16 levels and a mean
// difference of at most 0.25 levels.
constexpr int kThreshold = 16;
constexpr double kMaxOverFraction = 1e-3;
constexpr double kMaxMean = 0.25;
inline bool within_tolerance(const Diff& d) {
  return d.same_size && d.over_fraction <= kMaxOverFraction && d.mean <= kMaxMean;
}

}  // namespace ratchet::test

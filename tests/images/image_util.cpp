#include "image_util.h"

#include <stb_image.h>  // declarations only: the implementation is in libstb.so

#include <algorithm>
#include <cstdlib>

namespace ratchet::test {

Image read_png(const std::string& path) {
  Image im;
  int n = 0;
  unsigned char* p = stbi_load(path.c_str(), &im.w, &im.h, &n, 3);
  if (!p) {
    im.w = im.h = 0;
    return im;
  }
  im.rgb.assign(p, p + static_cast<std::size_t>(im.w) * im.h * 3);
  stbi_image_free(p);
  return im;
}

Diff compare(const Image& a, const Image& b, int threshold) {
  Diff d;
  if (a.w != b.w || a.h != b.h) {
    d.same_size = false;
    return d;
  }
  double sum = 0;
  const std::size_t n = static_cast<std::size_t>(a.w) * a.h;
  for (std::size_t k = 0; k < n; ++k) {
    int m = 0;
    for (int c = 0; c < 3; ++c) {
      const int v = std::abs(int(a.rgb[3 * k + c]) - int(b.rgb[3 * k + c]));
      m = std::max(m, v);
      sum += v;
    }
    d.max = std::max(d.max, m);
    d.over += m > threshold;
  }
  d.mean = n ? sum / (3.0 * static_cast<double>(n)) : 0.0;
  d.over_fraction = n ? static_cast<double>(d.over) / static_cast<double>(n) : 0.0;
  return d;
}

Image diff_image(const Image& a, const Image& b) {
  Image d;
  if (a.w != b.w || a.h != b.h) return d;
  d.w = a.w;
  d.h = a.h;
  d.rgb.resize(a.rgb.size());
  for (std::size_t k = 0; k < a.rgb.size(); ++k)
    d.rgb[k] = static_cast<std::uint8_t>(std::min(255, 8 * std::abs(int(a.rgb[k]) - int(b.rgb[k]))));
  return d;
}

}  // namespace ratchet::test

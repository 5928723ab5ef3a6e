// Packing text ("box Lx Ly", then "x y r" rows): read_packing either returns
// disks with finite positions, positive finite radii and a positive finite
// box, or throws std::invalid_argument with a message.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "ratchet/simulation.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ratchet::PackingFile p;
  try {
    p = ratchet::read_packing_text(text, "fuzz");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  bool ok = !p.r.empty() && p.x.size() == p.r.size() && p.y.size() == p.r.size() && p.box_w > 0 && p.box_h > 0 &&
            std::isfinite(p.box_w) && std::isfinite(p.box_h);
  for (std::size_t i = 0; ok && i < p.r.size(); ++i)
    ok = std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.r[i]) && p.r[i] > 0;
  if (!ok) {
    std::fprintf(stderr, "read_packing accepted an invalid packing\n");
    std::abort();
  }
  return 0;
}

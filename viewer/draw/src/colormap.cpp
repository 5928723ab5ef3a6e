#include "ratchet/draw/colormap.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ratchet::draw {

Rgba8 to_rgba8(const Rgba& c) {
  auto u = [](float v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  return {u(c.r), u(c.g), u(c.b), u(c.a)};
}

std::uint32_t to_imgui(const Rgba& c) {
  const Rgba8 b = to_rgba8(c);
  return static_cast<std::uint32_t>(b.r) | static_cast<std::uint32_t>(b.g) << 8 |
         static_cast<std::uint32_t>(b.b) << 16 | static_cast<std::uint32_t>(b.a) << 24;
}

namespace {

// Viridis at 9 evenly spaced stops (matplotlib's table), linearly interpolated:
// perceptually even enough for a legend and readable in grey.
constexpr std::array<std::array<float, 3>, 9> kViridis{{{0.267f, 0.005f, 0.329f},
                                                         {0.283f, 0.141f, 0.458f},
                                                         {0.254f, 0.265f, 0.530f},
                                                         {0.207f, 0.372f, 0.553f},
                                                         {0.164f, 0.471f, 0.558f},
                                                         {0.128f, 0.567f, 0.551f},
                                                         {0.135f, 0.659f, 0.518f},
                                                         {0.478f, 0.821f, 0.318f},
                                                         {0.993f, 0.906f, 0.144f}}};
// Blue - white - red (ColorBrewer RdBu ends), for signed quantities.
constexpr std::array<std::array<float, 3>, 5> kDiverging{{{0.129f, 0.400f, 0.675f},
                                                           {0.573f, 0.773f, 0.871f},
                                                           {0.969f, 0.969f, 0.969f},
                                                           {0.957f, 0.647f, 0.510f},
                                                           {0.698f, 0.094f, 0.169f}}};
// Qualitative steps (Tableau 10) for small integers.
constexpr std::array<std::array<float, 3>, 10> kDiscrete{{{0.60f, 0.60f, 0.60f},  // 0 contacts: rattlers in grey
                                                           {0.549f, 0.337f, 0.294f},
                                                           {0.839f, 0.153f, 0.157f},
                                                           {1.000f, 0.498f, 0.055f},
                                                           {0.737f, 0.741f, 0.133f},
                                                           {0.173f, 0.627f, 0.173f},
                                                           {0.090f, 0.745f, 0.812f},
                                                           {0.122f, 0.467f, 0.706f},
                                                           {0.580f, 0.404f, 0.741f},
                                                           {0.890f, 0.467f, 0.761f}}};

template <std::size_t N>
Rgba interpolate(const std::array<std::array<float, 3>, N>& table, double t) {
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
  const double s = t * static_cast<double>(N - 1);
  const std::size_t k = std::min(static_cast<std::size_t>(s), N - 2);
  const float f = static_cast<float>(s - static_cast<double>(k));
  const auto& a = table[k];
  const auto& b = table[k + 1];
  return {a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f, 1.0f};
}

}  // namespace

Rgba colormap(ColorMap map, double t) {
  switch (map) {
    case ColorMap::viridis: return interpolate(kViridis, t);
    case ColorMap::diverging: return interpolate(kDiverging, t);
    case ColorMap::discrete: break;
  }
  return {};
}

Rgba ColorScale::color_of(double value) const {
  if (map == ColorMap::discrete) {
    const long k = std::lround(value);
    const auto& c = kDiscrete[static_cast<std::size_t>(std::clamp(k, 0L, static_cast<long>(kDiscrete.size()) - 1))];
    return {c[0], c[1], c[2], 1.0f};
  }
  const double span = hi - lo;
  return colormap(map, span > 0 ? (value - lo) / span : 0.5);
}

const char* to_string(ColorField f) {
  switch (f) {
    case ColorField::uniform: return "uniform";
    case ColorField::radius: return "radius";
    case ColorField::rotation: return "rotation";
    case ColorField::coordination: return "coordination";
    case ColorField::displacement: return "displacement";
    case ColorField::vorticity: return "vorticity";
  }
  return "?";
}

bool parse_color_field(const std::string& s, ColorField& out) {
  for (ColorField f : {ColorField::uniform, ColorField::radius, ColorField::rotation, ColorField::coordination,
                       ColorField::displacement, ColorField::vorticity})
    if (s == to_string(f)) {
      out = f;
      return true;
    }
  return false;
}

}  // namespace ratchet::draw

// Colours: an RGBA8 type, the colour maps of the disk fields, and the scale
// (field, range) a picture was coloured with, for its legend.
#pragma once

#include <cstdint>
#include <string>

namespace ratchet::draw {

struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
};
struct Rgba8 {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  bool operator==(const Rgba8&) const = default;
};
Rgba8 to_rgba8(const Rgba& c);
std::uint32_t to_imgui(const Rgba& c);  // ImU32 (ABGR)

enum class ColorMap {
  viridis,   // sequential: radius, displacement magnitude
  diverging, // blue - white - red, symmetric about 0: rotation
  discrete   // a qualitative step per integer: coordination number
};

// t in [0, 1] (clamped); for `discrete` t is (value - lo) / (hi - lo) of an integer value.
Rgba colormap(ColorMap map, double t);

enum class ColorField { uniform, radius, rotation, coordination, displacement, vorticity };
const char* to_string(ColorField f);
// "radius", "rotation", "coordination", "displacement", "vorticity", "uniform"; false if unknown.
bool parse_color_field(const std::string& s, ColorField& out);

// How values were mapped to colours in one picture.
struct ColorScale {
  ColorField field = ColorField::uniform;
  ColorMap map = ColorMap::viridis;
  double lo = 0.0, hi = 1.0;
  std::string label;  // "radius / mm", ...
  bool valid = false; // false: the field was not available (e.g. no displacement field)
  Rgba color_of(double value) const;
};

}  // namespace ratchet::draw

// PNG output through stb (the implementation is compiled into libstb.so; we
// never define STB_IMAGE_WRITE_IMPLEMENTATION). Rows are top-down: GL's are
// bottom-up, flip them with flip_rows, never with stb's process-wide flag
// (docs/building.md §7).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ratchet::draw {

// Throws std::runtime_error naming the path and the reason unless a file
// can be created at `path` (checked before any long computation).
void check_writable(const std::string& path);
// RGB8, rows top-down; written to `path`.tmp and renamed, so that a failure
// leaves no half picture. Throws std::runtime_error.
void write_png(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);
// Bottom-up rows (glReadPixels, OSMesa) to top-down.
std::vector<std::uint8_t> flip_rows(const std::vector<std::uint8_t>& bottom_up, int w, int h, int channels);

}  // namespace ratchet::draw

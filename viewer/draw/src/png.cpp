#include "ratchet/draw/png.h"

#include <stb_image_write.h>  // declarations only: the implementation is compiled into libstb.so

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace ratchet::draw {

namespace fs = std::filesystem;

void check_writable(const std::string& path) {
  if (path.empty()) throw std::runtime_error("no output file given (--out FILE.png)");
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec))
    throw std::runtime_error("cannot write '" + path + "': it is a directory; give a file name such as " +
                             (p / "snapshot.png").string());
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error("cannot write '" + path + "': the directory '" + dir.string() + "' does not exist");
  const std::string probe = path + ".tmp";
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  std::fclose(f);
  std::remove(probe.c_str());
}

void write_png(const std::string& path, int w, int h, const std::vector<std::uint8_t>& rgb) {
  if (rgb.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3)
    throw std::runtime_error("write_png: the pixel buffer does not match " + std::to_string(w) + "x" +
                             std::to_string(h));
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
  struct Sink {
    std::FILE* f;
    bool ok = true;
  } sink{f};
  auto put = [](void* ctx, void* data, int size) {
    auto* s = static_cast<Sink*>(ctx);
    s->ok = s->ok && std::fwrite(data, 1, static_cast<std::size_t>(size), s->f) == static_cast<std::size_t>(size);
  };
  const int enc = stbi_write_png_to_func(put, &sink, w, h, 3, rgb.data(), w * 3);
  const bool ok = enc != 0 && sink.ok && std::fflush(f) == 0;
  const int err = errno;
  std::fclose(f);
  if (!ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "': " + (enc ? std::strerror(err) : "PNG encoding failed"));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot move '" + tmp + "' to '" + path + "': " + std::strerror(e));
  }
}

std::vector<std::uint8_t> flip_rows(const std::vector<std::uint8_t>& bottom_up, int w, int h, int channels) {
  const std::size_t row = static_cast<std::size_t>(w) * static_cast<std::size_t>(channels);
  std::vector<std::uint8_t> out(bottom_up.size());
  for (int y = 0; y < h; ++y)
    std::memcpy(out.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(h - 1 - y) * row, row);
  return out;
}

}  // namespace ratchet::draw

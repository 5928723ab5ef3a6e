#include "ratchet/assets.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace ratchet {

std::string assets_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (const char* env = std::getenv("RATCHET_ASSETS"); env && *env) {
    if (!fs::is_directory(env, ec))
      throw std::invalid_argument(std::string("RATCHET_ASSETS = '") + env +
                                  "' is not a directory: point it at an assets directory (with scenes/ and "
                                  "packings/), or unset it");
    return env;
  }
  // Relative to the program, so that an installed tree can be moved as a whole.
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = (exe.parent_path() / RATCHET_INSTALLED_ASSETS).lexically_normal();
    if (fs::is_directory(installed / "scenes", ec)) return installed.string();
  }
  if (fs::is_directory(fs::path(RATCHET_SOURCE_ASSETS) / "scenes", ec)) return RATCHET_SOURCE_ASSETS;
  const std::string installed =
      exe.empty() ? std::string("installed assets") : (exe.parent_path() / RATCHET_INSTALLED_ASSETS).string();
  throw std::invalid_argument("cannot find the shipped scenes: neither " + installed + " nor " +
                              RATCHET_SOURCE_ASSETS + " exists; set RATCHET_ASSETS to the assets directory, or "
                              "give the path of a scene file");
}

}  // namespace ratchet

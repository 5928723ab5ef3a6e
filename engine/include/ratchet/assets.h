// Where the shipped scenes, sweeps and packings are: the `assets` directory.
#pragma once

#include <string>

namespace ratchet {

// In this order: $RATCHET_ASSETS when set (an error if it is not a directory),
// the installed tree next to the running program (<prefix>/share/ratchet/assets
// for <prefix>/bin/ratchet), then the source tree the program was built from.
// Throws std::invalid_argument naming the places looked at when none exists.
std::string assets_dir();

}  // namespace ratchet

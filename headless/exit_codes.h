// The exit codes of every ratchet subcommand, in one place:
//   2  bad input (scene, packing, arguments, a checkpoint or run directory
//      that cannot be continued): nothing was run,
//   3  the run itself failed (NaN, blow-up, no rest reached),
//   1  anything else (I/O: an unwritable directory, a full disk; a missing library).
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>

#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"

namespace ratchet {

// A checkpoint that cannot be read (missing, truncated, damaged, another
// version) is bad input for every command that takes one: exit code 2.
inline Simulation load_checkpoint_input(const std::string& path, std::map<std::string, std::int64_t>* meta = nullptr) {
  try {
    return Simulation::load_checkpoint(path, meta);
  } catch (const RunError&) {
    throw;
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

template <class Body>
int with_exit_codes(Body&& body) {
  try {
    return body();
  } catch (const SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const RunError& e) {
    std::fprintf(stderr, "error: the run failed: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}

}  // namespace ratchet

// The exit codes of every ratchet subcommand, in one place:
//   2  bad input (scene, packing, arguments, a checkpoint or run directory
//      that cannot be continued): nothing was run,
//   3  the run itself failed (NaN, blow-up, no rest reached),
//   1  anything else (I/O: an unwritable directory, a full disk; a missing library).
#pragma once

#include <cstdio>
#include <stdexcept>

#include "ratchet/scene_io.h"
#include "ratchet/simulation.h"

namespace ratchet {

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

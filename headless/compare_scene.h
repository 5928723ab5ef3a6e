// The scene of run B in a comparison of two runs of one prepared sample
// (`ratchet run --compare`, `ratchet snapshot --compare`; docs/outputs.md#compare).
#pragma once

#include <string>

#include "ratchet/scene.h"

namespace ratchet {

// `a` with KEY=VALUE applied, or a SceneError / std::invalid_argument naming
// why that key cannot differ between two runs of one prepared sample (the
// sample fixes it) or why the value changes nothing.
Scene compare_scene(const Scene& a, const std::string& assignment);

}  // namespace ratchet

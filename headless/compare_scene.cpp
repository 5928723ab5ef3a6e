// The scene of run B in a comparison (`ratchet run --compare`, `ratchet
// snapshot --compare`): docs/outputs.md#compare.
#include "compare_scene.h"

#include <stdexcept>

#include "ratchet/scene_io.h"

namespace ratchet {

namespace {

// Keys that make another sample (the packing, its preparation) or that the
// prepared sample's state must agree with (adopt_prepared refuses another
// k_n, P0, density or disk order): they cannot differ between A and B.
bool fixed_by_the_sample(const std::string& key) {
  for (const char* prefix : {"particles.", "prep."})
    if (key.rfind(prefix, 0) == 0) return true;
  return key == "contact.k_n" || key == "loading.p0" || key == "integration.disk_order" || key == "name" ||
         key == "description";
}

}  // namespace

Scene compare_scene(const Scene& a, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = eq == std::string::npos ? assignment : assignment.substr(0, eq);
  if (eq == std::string::npos || key.empty())
    throw std::invalid_argument("--compare '" + assignment + "': expected KEY=VALUE, e.g. --compare "
                                "contact.tangential=objective");
  if (fixed_by_the_sample(key))
    throw std::invalid_argument("--compare " + key + ": both runs start from one prepared sample, which fixes " + key +
                                "; compare a key of the loading, the contact law (not contact.k_n), the "
                                "integration (not disk_order), the output or the analysis");
  Scene b = a;
  apply_override(b, assignment);
  if (scene_to_json(b) == scene_to_json(a))
    throw std::invalid_argument("--compare " + assignment + ": the scene has this value already, so A and B would "
                                "be the same run; give another value");
  return b;
}

}  // namespace ratchet

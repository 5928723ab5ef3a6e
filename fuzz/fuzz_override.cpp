// --set assignments on the default scene: apply_override either changes the
// scene to another valid one or throws SceneError and leaves it untouched.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ratchet/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ratchet::Scene scene;
  const std::string before = ratchet::scene_to_json(scene);
  try {
    ratchet::apply_override(scene, text);
  } catch (const ratchet::SceneError&) {
    if (ratchet::scene_to_json(scene) != before) {
      std::fprintf(stderr, "a rejected override changed the scene\n");
      std::abort();
    }
    return 0;
  }
  ratchet::validate(scene);
  const std::string json = ratchet::scene_to_json(scene);
  if (ratchet::scene_to_json(ratchet::parse_scene(json, "round trip")) != json) {
    std::fprintf(stderr, "an overridden scene does not round-trip:\n%s\n", json.c_str());
    std::abort();
  }
  return 0;
}

// Scene text: parse_scene must either return a valid scene or throw
// SceneError (its documented contract: every problem is a SceneError with a
// message). Any other exception, a crash or a sanitizer report is a bug. A
// parsed scene must survive scene_to_json -> parse_scene unchanged.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ratchet/scene_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ratchet::Scene scene;
  try {
    scene = ratchet::parse_scene(text, "fuzz");
  } catch (const ratchet::SceneError&) {
    return 0;
  }
  ratchet::validate(scene);  // parse_scene validated: this must not throw
  const std::string json = ratchet::scene_to_json(scene);
  const std::string again = ratchet::scene_to_json(ratchet::parse_scene(json, "round trip"));
  if (again != json) {
    std::fprintf(stderr, "scene_to_json does not round-trip:\n%s\n---\n%s\n", json.c_str(), again.c_str());
    std::abort();
  }
  return 0;
}

// Scene text (JSON, comments allowed) <-> Scene, with validation that names the
// key, the value and what is allowed. Every key is documented in docs/scenes.md.
#pragma once

#include <stdexcept>
#include <string>

#include "ratchet/scene.h"

namespace ratchet {

// Thrown for every problem with a scene: malformed text, unknown key, wrong
// type, out-of-range value. what() is a complete message for the user.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Parses and validates. `origin` (a file name) prefixes messages.
Scene parse_scene(const std::string& text, const std::string& origin = "scene");
Scene load_scene(const std::string& path);
// "section.key=value" as given to --set; the value is JSON (numbers, true,
// "strings" or bare words for enums and strings). Re-validates the scene.
void apply_override(Scene& scene, const std::string& assignment);
// Range and consistency checks (also run by parse_scene / apply_override).
void validate(const Scene& scene);
// A scene argument as users give it: an existing file, else the name of a
// shipped scene, assets_dir/scenes/NAME.json. Throws SceneError that lists
// the shipped names.
std::string find_scene(const std::string& arg, const std::string& assets_dir);
// The same with the shipped scenes of assets_dir() (ratchet/assets.h).
std::string find_scene(const std::string& arg);
// True when a file's first non-blank character opens a JSON scene ('{' or a
// comment) rather than a binary checkpoint.
bool looks_like_scene_text(const std::string& path);
// The JSON Schema (draft-07) of a scene file: every key with its type,
// default and range, from the same table and range checks as parse_scene.
std::string scene_schema();
// Every parameter, as pretty JSON text that parse_scene reads back identically.
std::string scene_to_json(const Scene& scene);

}  // namespace ratchet

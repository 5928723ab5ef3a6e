// Scene text (JSON) <-> Scene.
//
// One table (sections() and top_fields() below) lists every key with the
// member it fills. Parsing, the unknown-key messages and scene_to_json all walk
// that table, so a new Scene field needs one line there and one range in
// validate_scene(). Ranges and their reasons are documented in docs/scenes.md.
#include "ratchet/scene_io.h"

#include "ratchet/assets.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace ratchet {

const char* to_string(Integrator integrator) {
  switch (integrator) {
    case Integrator::gear5: return "gear5";
    case Integrator::verlet: return "verlet";
  }
  return "unknown";
}

const char* to_string(TangentialLaw law) {
  switch (law) {
    case TangentialLaw::classic: return "classic";
    case TangentialLaw::objective: return "objective";
  }
  return "unknown";
}

const char* to_string(DiskOrder order) {
  switch (order) {
    case DiskOrder::spatial: return "spatial";
    case DiskOrder::input: return "input";
  }
  return "unknown";
}

const char* to_string(PrepStart start) {
  switch (start) {
    case PrepStart::compress: return "compress";
    case PrepStart::as_prepared: return "as_prepared";
  }
  return "unknown";
}

const char* to_string(WindowRule rule) {
  switch (rule) {
    case WindowRule::second_half: return "second_half";
    case WindowRule::steady: return "steady";
  }
  return "unknown";
}

namespace {

// Ordered, so that scene_to_json lists keys in the order of scene.h.
using Json = nlohmann::ordered_json;

[[noreturn]] void fail(const std::string& origin, const std::string& message) {
  throw SceneError(origin + ": " + message);
}

// ---------------------------------------------------------------- formatting

// A JSON value as the user wrote it, cut short so that a whole misplaced
// section does not flood the message.
std::string show(const Json& value) {
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  constexpr std::size_t kMax = 60;
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

// Numbers in range messages: integers without an exponent (2000000, not
// 2e+06), everything else in the shortest form that reads back exactly.
std::string format_number(double v) {
  char buf[64];
  const bool integral = std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15;
  const auto end = integral ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, 0).ptr
                            : std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitute = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, substitute});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// The closest candidate, if it is close enough to be a plausible typo.
std::string closest(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : candidates) {
    const std::size_t d = edit_distance(key, candidate);
    if (d < best_distance) best_distance = d, best = candidate;
  }
  const std::size_t tolerance = std::max<std::size_t>(1, std::min(key.size(), best.size()) / 3);
  return best_distance <= tolerance ? best : std::string();
}

// ------------------------------------------------------- reading one value

// Where a value sits, for messages: "scene.json: loading.delta_sigma = ...".
struct Where {
  const std::string& origin;
  std::string path;
};

[[noreturn]] void wrong_type(const Where& where, const Json& value, const std::string& expected) {
  fail(where.origin, where.path + " = " + show(value) + " has the wrong type: expected " + expected);
}

void read_value(const Json& value, const Where& where, double& out) {
  if (!value.is_number()) wrong_type(where, value, "a number");
  out = value.get<double>();
  // nlohmann already refuses 1e400; this keeps the promise for any other source.
  if (!std::isfinite(out)) fail(where.origin, where.path + " = " + show(value) + " is not a finite number");
}

template <class Int>
  requires(std::integral<Int> && !std::same_as<Int, bool>)
void read_value(const Json& value, const Where& where, Int& out) {
  const char* expected = std::is_signed_v<Int> ? "an integer" : "a non-negative integer";
  bool in_range = false;
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    in_range = std::in_range<Int>(u);
    out = static_cast<Int>(u);
  } else if (value.is_number_integer()) {
    const auto i = value.get<std::int64_t>();
    in_range = std::in_range<Int>(i);
    out = static_cast<Int>(i);
  } else if (value.is_number_float()) {
    // "count": 1e6 is a reasonable way to write a count; 3.5 is not a count.
    const double d = value.get<double>();
    if (d != std::floor(d)) wrong_type(where, value, expected);
    const double limit = std::ldexp(1.0, std::numeric_limits<Int>::digits);
    in_range = d < limit && d >= (std::is_signed_v<Int> ? -limit : 0.0);
    if (in_range) out = static_cast<Int>(d);
  } else {
    wrong_type(where, value, expected);
  }
  if (!in_range) {
    fail(where.origin, where.path + " = " + show(value) + " is out of range: must be an integer in [" +
                           std::to_string(std::numeric_limits<Int>::min()) + ", " +
                           std::to_string(std::numeric_limits<Int>::max()) + "]");
  }
}

void read_value(const Json& value, const Where& where, bool& out) {
  if (!value.is_boolean()) wrong_type(where, value, "true or false");
  out = value.get<bool>();
}

void read_value(const Json& value, const Where& where, std::string& out) {
  if (!value.is_string()) wrong_type(where, value, "a string");
  out = value.get<std::string>();
}

constexpr std::array<Integrator, 2> all_values(Integrator) {
  return {Integrator::gear5, Integrator::verlet};
}
constexpr std::array<TangentialLaw, 2> all_values(TangentialLaw) {
  return {TangentialLaw::classic, TangentialLaw::objective};
}
constexpr std::array<DiskOrder, 2> all_values(DiskOrder) {
  return {DiskOrder::spatial, DiskOrder::input};
}
constexpr std::array<PrepStart, 2> all_values(PrepStart) {
  return {PrepStart::compress, PrepStart::as_prepared};
}
constexpr std::array<WindowRule, 2> all_values(WindowRule) {
  return {WindowRule::second_half, WindowRule::steady};
}

template <class Enum>
  requires std::is_enum_v<Enum>
void read_value(const Json& value, const Where& where, Enum& out) {
  std::vector<std::string> names;
  for (Enum e : all_values(Enum{})) names.push_back(std::string("\"") + to_string(e) + "\"");
  const std::string allowed = "one of " + join(names);
  if (!value.is_string()) wrong_type(where, value, "a string, " + allowed);
  for (Enum e : all_values(Enum{})) {
    if (value.get<std::string>() == to_string(e)) {
      out = e;
      return;
    }
  }
  fail(where.origin, where.path + " = " + show(value) + " is not allowed: must be " + allowed);
}

// The JSON Schema of what read_value accepts for a T (before the ranges of
// validate_scene, which scene_schema() adds).
template <class T>
Json schema_of_type() {
  if constexpr (std::is_same_v<T, bool>) {
    return {{"type", "boolean"}};
  } else if constexpr (std::is_same_v<T, std::string>) {
    return {{"type", "string"}};
  } else if constexpr (std::is_enum_v<T>) {
    Json names = Json::array();
    for (T e : all_values(T{})) names.push_back(to_string(e));
    return {{"type", "string"}, {"enum", names}};
  } else if constexpr (std::is_integral_v<T>) {
    return {{"type", "integer"}, {"minimum", std::numeric_limits<T>::min()}, {"maximum", std::numeric_limits<T>::max()}};
  } else {
    static_assert(std::is_floating_point_v<T>);
    return {{"type", "number"}};
  }
}

template <class T>
Json write_value(const T& value) {
  if constexpr (std::is_enum_v<T>) {
    return to_string(value);
  } else {
    return Json(value);
  }
}

// ---------------------------------------------------------------- the table

struct Field {
  std::string key;
  std::function<void(Scene&, const Json&, const Where&)> read;
  std::function<Json(const Scene&)> write;
  std::function<Json()> schema;
};

struct Section {
  std::string name;
  std::vector<Field> fields;
};

template <class T>
Field top_field(const char* key, T Scene::*member) {
  return {key, [member](Scene& s, const Json& v, const Where& w) { read_value(v, w, s.*member); },
          [member](const Scene& s) { return write_value(s.*member); }, &schema_of_type<T>};
}

template <class S, class T>
Field section_field(const char* key, S Scene::*section, T S::*member) {
  return {key, [=](Scene& s, const Json& v, const Where& w) { read_value(v, w, s.*section.*member); },
          [=](const Scene& s) { return write_value(s.*section.*member); }, &schema_of_type<T>};
}

// The key is spelled by the preprocessor from the member name, so keys are
// exactly the field names of scene.h and cannot drift from them.
#define RATCHET_FIELD(section, Type, member) section_field(#member, &Scene::section, &Type::member)

const std::vector<Field>& top_fields() {
  static const std::vector<Field> fields = {top_field("name", &Scene::name),
                                            top_field("description", &Scene::description)};
  return fields;
}

const std::vector<Section>& sections() {
  static const std::vector<Section> table = {
      {"particles",
       {RATCHET_FIELD(particles, ParticleParams, count), RATCHET_FIELD(particles, ParticleParams, radius_mean),
        RATCHET_FIELD(particles, ParticleParams, radius_sd), RATCHET_FIELD(particles, ParticleParams, radius_min),
        RATCHET_FIELD(particles, ParticleParams, radius_max), RATCHET_FIELD(particles, ParticleParams, density),
        RATCHET_FIELD(particles, ParticleParams, seed),
        RATCHET_FIELD(particles, ParticleParams, initial_solid_fraction),
        RATCHET_FIELD(particles, ParticleParams, packing)}},
      {"contact",
       {RATCHET_FIELD(contact, ContactParams, k_n), RATCHET_FIELD(contact, ContactParams, kt_over_kn),
        RATCHET_FIELD(contact, ContactParams, mu), RATCHET_FIELD(contact, ContactParams, mu_wall),
        RATCHET_FIELD(contact, ContactParams, inv_gamma_n), RATCHET_FIELD(contact, ContactParams, inv_gamma_t),
        RATCHET_FIELD(contact, ContactParams, inv_gamma_b), RATCHET_FIELD(contact, ContactParams, tangential)}},
      {"walls", {RATCHET_FIELD(walls, WallParams, mass_rows), RATCHET_FIELD(walls, WallParams, damping_ratio)}},
      {"prep",
       {RATCHET_FIELD(prep, PrepParams, mu), RATCHET_FIELD(prep, PrepParams, start),
        RATCHET_FIELD(prep, PrepParams, phi_target), RATCHET_FIELD(prep, PrepParams, phi_tolerance),
        RATCHET_FIELD(prep, PrepParams, p0_ramp), RATCHET_FIELD(prep, PrepParams, global_damping),
        RATCHET_FIELD(prep, PrepParams, rest_ke), RATCHET_FIELD(prep, PrepParams, rest_stress),
        RATCHET_FIELD(prep, PrepParams, rest_hold), RATCHET_FIELD(prep, PrepParams, max_time)}},
      {"loading",
       {RATCHET_FIELD(loading, LoadingParams, p0), RATCHET_FIELD(loading, LoadingParams, delta_sigma),
        RATCHET_FIELD(loading, LoadingParams, t0), RATCHET_FIELD(loading, LoadingParams, cycles)}},
      {"integration",
       {RATCHET_FIELD(integration, IntegrationParams, integrator),
        RATCHET_FIELD(integration, IntegrationParams, dt_fraction), RATCHET_FIELD(integration, IntegrationParams, dt),
        RATCHET_FIELD(integration, IntegrationParams, skin), RATCHET_FIELD(integration, IntegrationParams, threads),
        RATCHET_FIELD(integration, IntegrationParams, disk_order)}},
      {"output",
       {RATCHET_FIELD(output, OutputParams, series_per_cycle), RATCHET_FIELD(output, OutputParams, checkpoint_every),
        RATCHET_FIELD(output, OutputParams, energy), RATCHET_FIELD(output, OutputParams, fields),
        RATCHET_FIELD(output, OutputParams, contact_displacements),
        RATCHET_FIELD(output, OutputParams, vtk_every), RATCHET_FIELD(output, OutputParams, vtk_ascii)}},
      {"analysis",
       {RATCHET_FIELD(analysis, AnalysisParams, samples_per_cycle),
        RATCHET_FIELD(analysis, AnalysisParams, shakedown_ratio),
        RATCHET_FIELD(analysis, AnalysisParams, collapse_strain),
        RATCHET_FIELD(analysis, AnalysisParams, accel_sigmas),
        RATCHET_FIELD(analysis, AnalysisParams, accel_ratio),
        RATCHET_FIELD(analysis, AnalysisParams, rattler_contacts),
        RATCHET_FIELD(analysis, AnalysisParams, persistence_lags),
        RATCHET_FIELD(analysis, AnalysisParams, window),
        RATCHET_FIELD(analysis, AnalysisParams, ratchet_cycles),
        RATCHET_FIELD(analysis, AnalysisParams, ratchet_slip)}},
  };
  return table;
}

#undef RATCHET_FIELD

const Field* find_field(const std::vector<Field>& fields, const std::string& key) {
  for (const auto& f : fields)
    if (f.key == key) return &f;
  return nullptr;
}

const Section* find_section(const std::string& name) {
  for (const auto& s : sections())
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> keys_of(const std::vector<Field>& fields) {
  std::vector<std::string> keys;
  for (const auto& f : fields) keys.push_back(f.key);
  return keys;
}

std::vector<std::string> top_level_keys() {
  std::vector<std::string> keys = keys_of(top_fields());
  for (const auto& s : sections()) keys.push_back(s.name);
  return keys;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// "did you mean ...": a key of another section (a misplaced key, up to case)
// beats a near miss within the right place (a typo).
std::string suggestion(const std::string& key, const std::vector<std::string>& here, const Section* current) {
  for (const auto& s : sections()) {
    if (&s == current) continue;
    for (const auto& f : s.fields)
      if (lower(f.key) == lower(key)) return s.name + "." + f.key;
  }
  return closest(key, here);
}

// ------------------------------------------------------------- reading a doc

[[noreturn]] void unknown_key(const std::string& origin, const std::string& what, const std::string& key,
                              const std::vector<std::string>& known, const Section* section) {
  const std::string guess = suggestion(key, known, section);
  const std::string list_name =
      section ? "known keys in '" + section->name + "'" : std::string("known top-level keys");
  fail(origin, "unknown " + what + " (" + (guess.empty() ? "" : "did you mean '" + guess + "'? ") + list_name +
                   ": " + join(known) + ")");
}

void read_section(Scene& scene, const Section& section, const Json& object, const std::string& origin) {
  if (!object.is_object()) wrong_type(Where{origin, section.name}, object, "an object { ... }");
  for (const auto& [key, value] : object.items()) {
    const std::string path = section.name + "." + key;
    const Field* field = find_field(section.fields, key);
    if (!field) unknown_key(origin, "key '" + path + "'", key, keys_of(section.fields), &section);
    field->read(scene, value, Where{origin, path});
  }
}

void read_scene(Scene& scene, const Json& doc, const std::string& origin) {
  if (!doc.is_object()) {
    fail(origin, std::string("a scene must be a JSON object { ... }, not ") + doc.type_name());
  }
  for (const auto& [key, value] : doc.items()) {
    if (const Field* field = find_field(top_fields(), key)) {
      field->read(scene, value, Where{origin, key});
    } else if (const Section* section = find_section(key)) {
      read_section(scene, *section, value, origin);
    } else {
      unknown_key(origin, "top-level key '" + key + "'", key, top_level_keys(), nullptr);
    }
  }
}

// nlohmann's what() starts with "[json.exception.parse_error.101] "; the
// rest (position and reason) is what a user needs.
std::string json_reason(const Json::exception& e) {
  const std::string what = e.what();
  const std::size_t end = what.find("] ");
  return end == std::string::npos ? what : what.substr(end + 2);
}

Json parse_json(const std::string& text, const std::string& origin) {
  try {
    return Json::parse(text, nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/true);
  } catch (const Json::exception& e) {
    fail(origin, "not valid JSON: " + json_reason(e));
  }
}

// ---------------------------------------------------------------- validation

// Range checks that print "key = value is out of range: must be ...". Every
// comparison is written so that NaN fails it.
// With a `record` map the checks record each key's range as JSON Schema
// keywords instead of checking it: scene_schema() gets its ranges from the
// very calls that validate.
class Ranges {
 public:
  explicit Ranges(const std::string& origin, std::map<std::string, Json>* record = nullptr)
      : origin_(origin), record_(record) {}

  void closed(const char* key, double v, double lo, double hi, const char* why = nullptr) const {
    if (note(key, {{"minimum", lo}, {"maximum", hi}}, why)) return;
    if (!(v >= lo && v <= hi)) reject(key, format_number(v), "in [" + range(lo, hi) + "]", why);
  }
  void open_closed(const char* key, double v, double lo, double hi, const char* why = nullptr) const {
    if (note(key, {{"exclusiveMinimum", lo}, {"maximum", hi}}, why)) return;
    if (!(v > lo && v <= hi)) reject(key, format_number(v), "in (" + range(lo, hi) + "]", why);
  }
  void positive(const char* key, double v, const char* why = nullptr) const {
    if (note(key, {{"exclusiveMinimum", 0}}, why)) return;
    if (!(v > 0 && std::isfinite(v))) reject(key, format_number(v), "finite and > 0", why);
  }
  void non_negative(const char* key, double v, const char* why = nullptr) const {
    if (note(key, {{"minimum", 0}}, why)) return;
    if (!(v >= 0 && std::isfinite(v))) reject(key, format_number(v), "finite and >= 0", why);
  }
  void closed(const char* key, int v, int lo, int hi, const char* why = nullptr) const {
    if (note(key, {{"minimum", lo}, {"maximum", hi}}, why)) return;
    if (v < lo || v > hi) reject(key, std::to_string(v), "in [" + range(lo, hi) + "]", why);
  }
  void non_negative(const char* key, int v, const char* why = nullptr) const {
    if (note(key, {{"minimum", 0}}, why)) return;
    if (v < 0) reject(key, std::to_string(v), ">= 0", why);
  }

  [[noreturn]] void fail_here(const std::string& message) const { fail(origin_, message); }

 private:
  bool note(const char* key, Json keywords, const char* why) const {
    if (!record_) return false;
    if (why) keywords["description"] = why;
    Json& entry = (*record_)[key];
    for (auto& [k, v] : keywords.items()) entry[k] = v;
    return true;
  }

  static std::string range(double lo, double hi) { return format_number(lo) + ", " + format_number(hi); }

  [[noreturn]] void reject(const char* key, const std::string& value, const std::string& allowed,
                           const char* why) const {
    fail(origin_, std::string(key) + " = " + value + " is out of range: must be " + allowed +
                      (why ? std::string(" (") + why + ")" : std::string()));
  }

  const std::string& origin_;
  std::map<std::string, Json>* record_;
};

// The name becomes part of output paths, hence the file-name-safe alphabet.
// check_name's rule as a JSON Schema pattern, for scene_schema().
constexpr const char* kNamePattern = "^[A-Za-z0-9_.-]+$";

void check_name(const Ranges& ranges, const std::string& name) {
  const bool safe_chars = std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '-';
  });
  if (name.empty() || !safe_chars || name == "." || name == "..") {
    ranges.fail_here("name = " + show(Json(name)) +
                     " is not allowed: must be non-empty, only letters, digits, '_', '.', '-', and not '.' or '..'");
  }
}

void check_particles(const Ranges& r, const ParticleParams& p) {
  r.closed("particles.count", p.count, 1, 2'000'000);
  r.positive("particles.radius_mean", p.radius_mean);
  r.closed("particles.radius_sd", p.radius_sd, 0.0, 1.0, "a standard deviation relative to radius_mean");
  r.open_closed("particles.radius_min", p.radius_min, 0.0, 1.0, "relative to radius_mean");
  r.closed("particles.radius_max", p.radius_max, 1.0, 20.0, "relative to radius_mean");
  if (!(p.radius_min < p.radius_max)) {
    r.fail_here("particles.radius_min = " + format_number(p.radius_min) + " and particles.radius_max = " +
                format_number(p.radius_max) + " leave no room for radii: radius_min must be < radius_max");
  }
  r.positive("particles.density", p.density);
  r.open_closed("particles.initial_solid_fraction", p.initial_solid_fraction, 0.0, 0.7,
                "of the loose starting grid; equal disks on a square grid touch at pi/4 = 0.785");
}

void check_contact(const Ranges& r, const ContactParams& c) {
  r.positive("contact.k_n", c.k_n);
  r.closed("contact.kt_over_kn", c.kt_over_kn, 0.0, 10.0);
  r.closed("contact.mu", c.mu, 0.0, 10.0);
  r.closed("contact.mu_wall", c.mu_wall, 0.0, 10.0);
  const char* damping = "a damping time in t_s; 0 means no damping";
  r.non_negative("contact.inv_gamma_n", c.inv_gamma_n, damping);
  r.non_negative("contact.inv_gamma_t", c.inv_gamma_t, damping);
  r.non_negative("contact.inv_gamma_b", c.inv_gamma_b, damping);
}

void check_walls(const Ranges& r, const WallParams& w) {
  r.open_closed("walls.mass_rows", w.mass_rows, 0.0, 1e6, "in masses of one row of mean disks");
  r.closed("walls.damping_ratio", w.damping_ratio, 0.0, 100.0);
}

void check_prep(const Ranges& r, const PrepParams& p) {
  r.closed("prep.mu", p.mu, -1.0, 10.0, "friction during the compression; -1 = contact.mu");
  r.closed("prep.phi_target", p.phi_target, 0.0, 0.99, "0 = off; a solid fraction reached by choosing prep.mu");
  r.open_closed("prep.phi_tolerance", p.phi_tolerance, 0.0, 0.05);
  if (p.mu < 0.0 && p.mu != -1.0)
    r.fail_here("prep.mu = " + format_number(p.mu) + " is not allowed: the friction during the compression is 0 to "
                "10, or -1 for contact.mu");
  r.positive("prep.p0_ramp", p.p0_ramp);
  r.positive("prep.global_damping", p.global_damping);
  r.positive("prep.rest_ke", p.rest_ke);
  r.positive("prep.rest_stress", p.rest_stress);
  r.positive("prep.rest_hold", p.rest_hold);
  r.positive("prep.max_time", p.max_time);
}

void check_loading(const Ranges& r, const LoadingParams& l) {
  r.open_closed("loading.p0", l.p0, 0.0, 0.1, "in units of k_n: beyond 0.1 overlaps are no longer small");
  r.closed("loading.delta_sigma", l.delta_sigma, 0.0, 4.0);
  r.positive("loading.t0", l.t0);
  r.closed("loading.cycles", l.cycles, 0, 10'000'000);
}

void check_integration(const Ranges& r, const IntegrationParams& i) {
  r.open_closed("integration.dt_fraction", i.dt_fraction, 0.0, 1.0,
                "a fraction of the integrator's stability bound, which the engine computes; above 1 the "
                "time step would exceed it");
  r.non_negative("integration.dt", i.dt, "in s; 0 = use dt_fraction; the engine refuses a dt above the bound");
  r.open_closed("integration.skin", i.skin, 0.0, 5.0, "in mean radii");
  r.closed("integration.threads", i.threads, 1, 256);
}

void check_output(const Ranges& r, const OutputParams& o) {
  r.closed("output.series_per_cycle", o.series_per_cycle, 1, 100'000);
  r.closed("output.checkpoint_every", o.checkpoint_every, 0, 1'000'000, "0 = only at exit");
  r.non_negative("output.vtk_every", o.vtk_every, "0 = no VTK files");
}

void check_analysis(const Ranges& r, const AnalysisParams& a) {
  r.closed("analysis.samples_per_cycle", a.samples_per_cycle, 16, 1'000'000);
  r.positive("analysis.shakedown_ratio", a.shakedown_ratio);
  r.positive("analysis.collapse_strain", a.collapse_strain);
  r.closed("analysis.accel_sigmas", a.accel_sigmas, 2.0, 100.0,
           "below sqrt(3) = 1.73 a single jump on a steady drift counts as an acceleration");
  r.open_closed("analysis.accel_ratio", a.accel_ratio, 1.0, 1000.0,
                "at 1 or below a rate that has not grown counts as an acceleration");
  r.closed("analysis.rattler_contacts", a.rattler_contacts, 1, 6,
           "load-bearing contacts a disk needs not to be a rattler: 2 with friction, 3 without");
  r.closed("analysis.persistence_lags", a.persistence_lags, 0, 1000, "0 = no persistence correlations");
  r.closed("analysis.ratchet_cycles", a.ratchet_cycles, 2, 1000,
           "cycles in a row a contact must slide the same way to be a ratchet contact (2: the previous cycle's way)");
  r.open_closed("analysis.ratchet_slip", a.ratchet_slip, 0.0, 1.0,
                "the least sliding displacement over a cycle, in mean radii, that counts as a slip");
}

void validate_scene(const Scene& scene, const std::string& origin, std::map<std::string, Json>* record = nullptr) {
  const Ranges ranges(origin, record);
  check_name(ranges, scene.name);
  check_particles(ranges, scene.particles);
  check_contact(ranges, scene.contact);
  check_walls(ranges, scene.walls);
  check_prep(ranges, scene.prep);
  if (scene.prep.phi_target > 0.0 && scene.prep.start == PrepStart::as_prepared)
    ranges.fail_here("prep.phi_target needs a compression, and prep.start = \"as_prepared\" has none: set one of "
                     "them only");
  if (scene.prep.start == PrepStart::as_prepared && scene.particles.packing.empty())
    ranges.fail_here("prep.start = \"as_prepared\" needs particles.packing: a checkpoint written by "
                     "`ratchet prepare SCENE --out FILE.ckpt`");
  check_loading(ranges, scene.loading);
  check_integration(ranges, scene.integration);
  check_output(ranges, scene.output);
  check_analysis(ranges, scene.analysis);
}

// --------------------------------------------------------------- overrides

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

// JSON if it is JSON, else the text itself, so that enums and names need no
// shell-hostile quotes: --set integration.integrator=verlet.
Json override_value(const std::string& text, const std::string& origin) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error&) {
    return Json(text);
  } catch (const Json::exception& e) {  // e.g. 1e400: a number, but not a finite one
    fail(origin, "the value is out of range: " + json_reason(e));
  }
}

std::vector<std::string> split_path(const std::string& path, const std::string& origin) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (parts.back().empty()) fail(origin, "malformed key '" + path + "': expected section.key=value");
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// ------------------------------------------------------------------- files

std::string read_file(const std::string& path) {
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) fail(path, std::string("cannot open the scene file: ") + std::strerror(errno));
  std::string text;
  char buffer[1 << 16];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) text.append(buffer, n);
  if (std::ferror(file.get())) fail(path, std::string("cannot read the scene file: ") + std::strerror(errno));
  return text;
}

// A relative packing is relative to the scene file. It is stored absolute so
// that the copy of the scene a run writes next to its output (scene_to_json)
// still points at the same file when loaded from there.
void resolve_packing(Scene& scene, const std::string& scene_path) {
  namespace fs = std::filesystem;
  const fs::path packing = scene.particles.packing;
  if (packing.empty() || packing.is_absolute()) return;
  scene.particles.packing = fs::absolute(fs::path(scene_path).parent_path() / packing).lexically_normal().string();
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& origin) {
  Scene scene;
  read_scene(scene, parse_json(text, origin), origin);
  validate_scene(scene, origin);
  return scene;
}

Scene load_scene(const std::string& path) {
  Scene scene = parse_scene(read_file(path), path);
  resolve_packing(scene, path);
  return scene;
}

void apply_override(Scene& scene, const std::string& assignment) {
  const std::string origin = "--set '" + assignment + "'";
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) fail(origin, "expected section.key=value, e.g. loading.delta_sigma=0.3");
  const std::vector<std::string> path = split_path(trim(assignment.substr(0, eq)), origin);

  // Nest the value under its path and read it like a scene file, so that
  // --set gives exactly the messages a file would (and "particles={...}"
  // sets several keys of one section at once).
  Json doc = override_value(trim(assignment.substr(eq + 1)), origin);
  for (auto part = path.rbegin(); part != path.rend(); ++part) {
    Json outer = Json::object();
    outer[*part] = std::move(doc);
    doc = std::move(outer);
  }
  Scene updated = scene;  // untouched on error
  read_scene(updated, doc, origin);
  validate_scene(updated, origin);
  scene = std::move(updated);
}

void validate(const Scene& scene) { validate_scene(scene, "scene"); }

std::string scene_to_json(const Scene& scene) {
  Json doc = Json::object();
  for (const auto& field : top_fields()) doc[field.key] = field.write(scene);
  for (const auto& section : sections()) {
    Json object = Json::object();
    for (const auto& field : section.fields) object[field.key] = field.write(scene);
    doc[section.name] = std::move(object);
  }
  // replace: a description built in code may hold invalid UTF-8; never throw here.
  return doc.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string scene_schema() {
  std::map<std::string, Json> ranges;
  const std::string origin = "schema";
  validate_scene(Scene{}, origin, &ranges);
  const Scene defaults;
  auto property = [&](const Field& field, const std::string& path) {
    Json p = field.schema();
    p["default"] = field.write(defaults);
    if (const auto r = ranges.find(path); r != ranges.end())
      for (auto& [k, v] : r->second.items()) p[k] = v;
    return p;
  };
  Json doc = {{"$schema", "http://json-schema.org/draft-07/schema#"},
              {"$id", "https://ratchet.invalid/scene.schema.json"},
              {"title", "Ratchet scene"},
              {"description",
               "Every key of a Ratchet scene (docs/scenes.md), with its type, default and range, generated by "
               "`ratchet schema` from the table the parser reads. Not expressed here: radius_min < radius_max, "
               "and the time step's stability bound, which the engine checks when it builds the sample."},
              {"type", "object"},
              {"additionalProperties", false}};
  Json props = Json::object();
  for (const auto& field : top_fields()) props[field.key] = property(field, field.key);
  props["name"]["pattern"] = kNamePattern;
  props["name"]["not"] = {{"enum", {".", ".."}}};
  for (const auto& section : sections()) {
    Json object = {{"type", "object"}, {"additionalProperties", false}};
    Json fields = Json::object();
    for (const auto& field : section.fields) fields[field.key] = property(field, section.name + "." + field.key);
    object["properties"] = std::move(fields);
    props[section.name] = std::move(object);
  }
  doc["properties"] = std::move(props);
  return doc.dump(2) + "\n";
}

std::string find_scene(const std::string& arg, const std::string& assets_dir) {
  namespace fs = std::filesystem;
  if (fs::exists(arg)) return arg;
  const fs::path dir = fs::path(assets_dir) / "scenes";
  const fs::path shipped = dir / (arg + ".json");
  if (fs::exists(shipped)) return shipped.string();
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += " " + n;
  throw SceneError("no file '" + arg + "' and no shipped scene of that name in " + dir.string() + " (shipped:" +
                   (list.empty() ? std::string(" none") : list) + ")");
}

std::string find_scene(const std::string& arg) {
  if (std::filesystem::exists(arg)) return arg;
  return find_scene(arg, assets_dir());
}

bool looks_like_scene_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  char c = 0;
  while (f.get(c))
    if (!std::isspace(static_cast<unsigned char>(c))) return c == '{' || c == '/';
  return false;
}

}  // namespace ratchet

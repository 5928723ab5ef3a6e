// Scene parsing, validation, overrides and serialization (scene_io.h).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include "ratchet/scene_io.h"

namespace fs = std::filesystem;
using ratchet::Integrator;
using ratchet::Scene;
using ratchet::SceneError;
using ratchet::TangentialLaw;
using testing::AllOf;
using testing::HasSubstr;

namespace {

// The message of the SceneError that parsing `text` throws ("" if none).
std::string parse_error(const std::string& text, const std::string& origin = "scene.json") {
  try {
    ratchet::parse_scene(text, origin);
  } catch (const SceneError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SceneError for: " << text;
  return "";
}

std::string override_error(Scene& scene, const std::string& assignment) {
  try {
    ratchet::apply_override(scene, assignment);
  } catch (const SceneError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no SceneError for --set " << assignment;
  return "";
}

// A fresh directory, removed with its contents at the end of the test.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "ratchet_scene_io_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// A scene that differs from the defaults in every field, with values chosen
// to catch lossy number formatting.
Scene modified_scene() {
  Scene s;
  s.name = "modified-scene_1.0";
  s.description = "quotes \" and unicode \xc2\xb5 and\nnewlines";
  auto& p = s.particles;
  p.count = 1234, p.radius_mean = 0.1 + 0.2, p.radius_sd = 1.0 / 3.0, p.radius_min = 0.25, p.radius_max = 3.0;
  p.density = 2500.0, p.seed = std::numeric_limits<std::uint64_t>::max(), p.initial_solid_fraction = 0.123456789012345678;
  p.packing = "packings/p.txt";
  auto& c = s.contact;
  c.k_n = 1e6 + 1e-9, c.kt_over_kn = 0.5, c.mu = 0.3, c.mu_wall = 0.05;
  c.inv_gamma_n = 0.0, c.inv_gamma_t = 1e300, c.inv_gamma_b = 123.456, c.tangential = TangentialLaw::objective;
  s.walls.mass_rows = 0.7, s.walls.damping_ratio = 0.0;
  auto& pr = s.prep;
  pr.p0_ramp = 1.5, pr.global_damping = 0.01, pr.rest_ke = 1e-12, pr.rest_stress = 5e-4, pr.rest_hold = 10.0;
  pr.max_time = 1e7;
  s.loading.p0 = 1e-4, s.loading.delta_sigma = 0.35, s.loading.t0 = 1e5, s.loading.cycles = 0;
  auto& i = s.integration;
  i.integrator = Integrator::verlet, i.dt_fraction = 0.999999999999999, i.dt = 1.25e-7, i.skin = 0.3, i.threads = 2;
  auto& o = s.output;
  o.series_per_cycle = 7, o.checkpoint_every = 0, o.energy = false, o.fields = true, o.contact_displacements = true;
  o.vtk_every = 3;
  s.analysis.samples_per_cycle = 16, s.analysis.shakedown_ratio = 1e-3, s.analysis.collapse_strain = 0.1;
  s.analysis.accel_sigmas = 4.5, s.analysis.accel_ratio = 1.5;
  return s;
}

// The number of members of an aggregate, by trying ever longer brace lists
// of a value convertible to anything.
struct AnyField {
  template <class T>
  operator T() const;
};
template <class T, class... Fields>
constexpr std::size_t field_count() {
  if constexpr (requires { T{Fields{}..., AnyField{}}; }) {
    return field_count<T, Fields..., AnyField>();
  } else {
    return sizeof...(Fields);
  }
}

}  // namespace

// -------------------------------------------------------------- round trips

TEST(SceneIo, EmptyObjectGivesDefaults) {
  EXPECT_EQ(ratchet::scene_to_json(ratchet::parse_scene("{}")), ratchet::scene_to_json(Scene{}));
}

TEST(SceneIo, DefaultsRoundTrip) {
  const std::string text = ratchet::scene_to_json(Scene{});
  EXPECT_EQ(ratchet::scene_to_json(ratchet::parse_scene(text)), text);
  // Every section and a few keys are spelled as in scene.h.
  EXPECT_THAT(text, AllOf(HasSubstr("\"particles\": {"), HasSubstr("\"integrator\": \"gear5\""),
                          HasSubstr("\"tangential\": \"classic\""), HasSubstr("\"analysis\": {")));
}

TEST(SceneIo, ModifiedSceneRoundTrip) {
  const Scene original = modified_scene();
  ratchet::validate(original);
  const std::string text = ratchet::scene_to_json(original);
  const Scene back = ratchet::parse_scene(text);
  EXPECT_EQ(ratchet::scene_to_json(back), text);
  // Spot checks that the values, not only the text, came back bit for bit.
  EXPECT_EQ(back.particles.radius_mean, 0.1 + 0.2);
  EXPECT_EQ(back.particles.radius_sd, 1.0 / 3.0);
  EXPECT_EQ(back.particles.seed, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(back.contact.inv_gamma_t, 1e300);
  EXPECT_EQ(back.contact.tangential, TangentialLaw::objective);
  EXPECT_EQ(back.integration.integrator, Integrator::verlet);
  EXPECT_EQ(back.description, original.description);
  EXPECT_TRUE(back.output.fields);
  EXPECT_EQ(back.integration.dt, 1.25e-7);
}

TEST(SceneIo, MissingKeysKeepDefaultsAndCommentsAreAllowed) {
  const Scene s = ratchet::parse_scene(R"({
    // a line comment
    "name": "small",
    "loading": {"delta_sigma": 0.3 /* a block comment */},
    "particles": {"count": 1e3}
  })");
  EXPECT_EQ(s.name, "small");
  EXPECT_EQ(s.loading.delta_sigma, 0.3);
  EXPECT_EQ(s.loading.p0, Scene{}.loading.p0);
  EXPECT_EQ(s.loading.cycles, Scene{}.loading.cycles);
  EXPECT_EQ(s.particles.count, 1000);  // an integral float is a fine count
  EXPECT_EQ(s.contact.mu, Scene{}.contact.mu);
}

// Guards the key table against members added to scene.h and forgotten in
// scene_io.cpp (then also add the range to validate and the key to docs/scenes.md).
TEST(SceneIo, EveryMemberHasAKey) {
  const auto doc = nlohmann::json::parse(ratchet::scene_to_json(Scene{}));
  EXPECT_EQ(doc.size(), field_count<Scene>());
  EXPECT_EQ(doc["particles"].size(), field_count<ratchet::ParticleParams>());
  EXPECT_EQ(doc["contact"].size(), field_count<ratchet::ContactParams>());
  EXPECT_EQ(doc["walls"].size(), field_count<ratchet::WallParams>());
  EXPECT_EQ(doc["prep"].size(), field_count<ratchet::PrepParams>());
  EXPECT_EQ(doc["loading"].size(), field_count<ratchet::LoadingParams>());
  EXPECT_EQ(doc["integration"].size(), field_count<ratchet::IntegrationParams>());
  EXPECT_EQ(doc["output"].size(), field_count<ratchet::OutputParams>());
  EXPECT_EQ(doc["analysis"].size(), field_count<ratchet::AnalysisParams>());
}

TEST(SceneIo, EnumNames) {
  EXPECT_STREQ(ratchet::to_string(Integrator::gear5), "gear5");
  EXPECT_STREQ(ratchet::to_string(Integrator::verlet), "verlet");
  EXPECT_STREQ(ratchet::to_string(TangentialLaw::classic), "classic");
  EXPECT_STREQ(ratchet::to_string(TangentialLaw::objective), "objective");
}

// ------------------------------------------------------------ bad scenes

TEST(SceneIo, MalformedJson) {
  EXPECT_THAT(parse_error("{\n  \"loading\": {\"p0\": 1e-3,}\n}", "bad.json"),
              AllOf(HasSubstr("bad.json: not valid JSON"), HasSubstr("line 2")));
  EXPECT_THAT(parse_error(""), HasSubstr("not valid JSON"));
  EXPECT_THAT(parse_error(R"({"loading": {"t0": 1e400}})"), AllOf(HasSubstr("not valid JSON"), HasSubstr("1e400")));
}

TEST(SceneIo, SceneMustBeAnObject) {
  EXPECT_THAT(parse_error("[1, 2]"), HasSubstr("scene.json: a scene must be a JSON object"));
}

TEST(SceneIo, UnknownKeyInSection) {
  EXPECT_EQ(parse_error(R"({"loading": {"delta_sgma": 0.3}})"),
            "scene.json: unknown key 'loading.delta_sgma' (did you mean 'delta_sigma'? known keys in 'loading': "
            "p0, delta_sigma, t0, cycles)");
  // Nothing close: no guess, but still the list.
  EXPECT_THAT(parse_error(R"({"walls": {"colour": 1}})"),
              AllOf(HasSubstr("unknown key 'walls.colour' (known keys in 'walls': mass_rows, damping_ratio)")));
}

TEST(SceneIo, MisplacedKeySuggestsItsSection) {
  EXPECT_THAT(parse_error(R"({"particles": {"mu": 0.2}})"),
              AllOf(HasSubstr("unknown key 'particles.mu'"), HasSubstr("did you mean 'contact.mu'?")));
  EXPECT_THAT(parse_error(R"({"count": 10})"),
              AllOf(HasSubstr("unknown top-level key 'count'"), HasSubstr("did you mean 'particles.count'?")));
  EXPECT_THAT(parse_error(R"({"K_n": 1})"), HasSubstr("did you mean 'contact.k_n'?"));
}

TEST(SceneIo, UnknownSection) {
  EXPECT_THAT(parse_error(R"({"partciles": {"count": 10}})"),
              AllOf(HasSubstr("scene.json: unknown top-level key 'partciles'"), HasSubstr("did you mean 'particles'?"),
                    HasSubstr("known top-level keys: name, description, particles, contact")));
}

TEST(SceneIo, WrongType) {
  EXPECT_EQ(parse_error(R"({"particles": {"count": "many"}})"),
            "scene.json: particles.count = \"many\" has the wrong type: expected an integer");
  EXPECT_THAT(parse_error(R"({"contact": {"mu": "0.1"}})"),
              HasSubstr("contact.mu = \"0.1\" has the wrong type: expected a number"));
  EXPECT_THAT(parse_error(R"({"output": {"energy": 1}})"),
              HasSubstr("output.energy = 1 has the wrong type: expected true or false"));
  EXPECT_THAT(parse_error(R"({"name": 7})"), HasSubstr("name = 7 has the wrong type: expected a string"));
  EXPECT_THAT(parse_error(R"({"loading": [1, 2]})"),
              HasSubstr("loading = [1,2] has the wrong type: expected an object"));
  EXPECT_THAT(parse_error(R"({"loading": {"t0": null}})"),
              HasSubstr("loading.t0 = null has the wrong type: expected a number"));
}

TEST(SceneIo, IntegerFields) {
  EXPECT_EQ(parse_error(R"({"particles": {"count": 3.5}})"),
            "scene.json: particles.count = 3.5 has the wrong type: expected an integer");
  EXPECT_THAT(parse_error(R"({"loading": {"cycles": 3000000000}})"),
              HasSubstr("loading.cycles = 3000000000 is out of range: must be an integer in [-2147483648, "
                        "2147483647]"));
  EXPECT_THAT(parse_error(R"({"particles": {"seed": -1}})"),
              HasSubstr("particles.seed = -1 is out of range: must be an integer in [0, 18446744073709551615]"));
  EXPECT_THAT(parse_error(R"({"particles": {"seed": 0.5}})"),
              HasSubstr("has the wrong type: expected a non-negative integer"));
  EXPECT_EQ(ratchet::parse_scene(R"({"particles": {"seed": 18446744073709551615}})").particles.seed,
            std::numeric_limits<std::uint64_t>::max());
}

TEST(SceneIo, BadEnum) {
  EXPECT_EQ(parse_error(R"({"integration": {"integrator": "rk4"}})"),
            "scene.json: integration.integrator = \"rk4\" is not allowed: must be one of \"gear5\", \"verlet\"");
  EXPECT_THAT(parse_error(R"({"contact": {"tangential": 1}})"),
              HasSubstr("contact.tangential = 1 has the wrong type: expected a string, one of \"classic\", "
                        "\"objective\""));
}

TEST(SceneIo, OutOfRangeMessage) {
  EXPECT_EQ(parse_error(R"({"loading": {"delta_sigma": -0.1}})"),
            "scene.json: loading.delta_sigma = -0.1 is out of range: must be in [0, 4]");
  EXPECT_THAT(parse_error(R"({"integration": {"dt_fraction": 1.5}})"),
              AllOf(HasSubstr("integration.dt_fraction = 1.5 is out of range: must be in (0, 1]"),
                    HasSubstr("stability bound")));
  EXPECT_THAT(parse_error(R"({"particles": {"count": 0}})"),
              HasSubstr("particles.count = 0 is out of range: must be in [1, 2000000]"));
}

// One out-of-range value per checked key: each must be refused, naming the key.
TEST(SceneIo, EveryRangeIsChecked) {
  struct Case {
    const char* json;
    const char* key;
  };
  const std::vector<Case> cases = {
      {R"({"particles": {"count": 2000001}})", "particles.count = 2000001"},
      {R"({"particles": {"radius_mean": 0}})", "particles.radius_mean = 0"},
      {R"({"particles": {"radius_sd": 1.01}})", "particles.radius_sd = 1.01"},
      {R"({"particles": {"radius_sd": -0.1}})", "particles.radius_sd = -0.1"},
      {R"({"particles": {"radius_min": 0}})", "particles.radius_min = 0"},
      {R"({"particles": {"radius_min": 1.1}})", "particles.radius_min = 1.1"},
      {R"({"particles": {"radius_max": 0.9}})", "particles.radius_max = 0.9"},
      {R"({"particles": {"radius_max": 21}})", "particles.radius_max = 21"},
      {R"({"particles": {"radius_min": 1, "radius_max": 1}})", "radius_min must be < radius_max"},
      {R"({"particles": {"density": -1}})", "particles.density = -1"},
      {R"({"particles": {"initial_solid_fraction": 0}})", "particles.initial_solid_fraction = 0"},
      {R"({"particles": {"initial_solid_fraction": 0.71}})", "particles.initial_solid_fraction = 0.71"},
      {R"({"contact": {"k_n": 0}})", "contact.k_n = 0"},
      {R"({"contact": {"kt_over_kn": 11}})", "contact.kt_over_kn = 11"},
      {R"({"contact": {"mu": -0.01}})", "contact.mu = -0.01"},
      {R"({"contact": {"mu_wall": 10.5}})", "contact.mu_wall = 10.5"},
      {R"({"contact": {"inv_gamma_n": -1}})", "contact.inv_gamma_n = -1"},
      {R"({"contact": {"inv_gamma_t": -1}})", "contact.inv_gamma_t = -1"},
      {R"({"contact": {"inv_gamma_b": -1}})", "contact.inv_gamma_b = -1"},
      {R"({"walls": {"mass_rows": 0}})", "walls.mass_rows = 0"},
      {R"({"walls": {"mass_rows": 2e6}})", "walls.mass_rows = 2000000"},
      {R"({"walls": {"damping_ratio": 101}})", "walls.damping_ratio = 101"},
      {R"({"prep": {"p0_ramp": 0}})", "prep.p0_ramp = 0"},
      {R"({"prep": {"global_damping": 0}})", "prep.global_damping = 0"},
      {R"({"prep": {"rest_ke": -1e-8}})", "prep.rest_ke = -1e-08"},
      {R"({"prep": {"rest_stress": 0}})", "prep.rest_stress = 0"},
      {R"({"prep": {"rest_hold": 0}})", "prep.rest_hold = 0"},
      {R"({"prep": {"max_time": 0}})", "prep.max_time = 0"},
      {R"({"loading": {"p0": 0}})", "loading.p0 = 0"},
      {R"({"loading": {"p0": 0.2}})", "loading.p0 = 0.2"},
      {R"({"loading": {"delta_sigma": 4.5}})", "loading.delta_sigma = 4.5"},
      {R"({"loading": {"t0": 0}})", "loading.t0 = 0"},
      {R"({"loading": {"cycles": -1}})", "loading.cycles = -1"},
      {R"({"loading": {"cycles": 10000001}})", "loading.cycles = 10000001"},
      {R"({"integration": {"dt_fraction": 0}})", "integration.dt_fraction = 0"},
      {R"({"integration": {"dt": -1e-7}})", "integration.dt = -1e-07"},
      {R"({"integration": {"skin": 0}})", "integration.skin = 0"},
      {R"({"integration": {"skin": 5.5}})", "integration.skin = 5.5"},
      {R"({"integration": {"threads": 0}})", "integration.threads = 0"},
      {R"({"integration": {"threads": 257}})", "integration.threads = 257"},
      {R"({"output": {"series_per_cycle": 0}})", "output.series_per_cycle = 0"},
      {R"({"output": {"series_per_cycle": 100001}})", "output.series_per_cycle = 100001"},
      {R"({"output": {"checkpoint_every": -1}})", "output.checkpoint_every = -1"},
      {R"({"output": {"checkpoint_every": 1000001}})", "output.checkpoint_every = 1000001"},
      {R"({"output": {"vtk_every": -1}})", "output.vtk_every = -1"},
      {R"({"analysis": {"samples_per_cycle": 15}})", "analysis.samples_per_cycle = 15"},
      {R"({"analysis": {"samples_per_cycle": 1000001}})", "analysis.samples_per_cycle = 1000001"},
      {R"({"analysis": {"shakedown_ratio": 0}})", "analysis.shakedown_ratio = 0"},
      {R"({"analysis": {"collapse_strain": 0}})", "analysis.collapse_strain = 0"},
      {R"({"analysis": {"accel_sigmas": 1.5}})", "analysis.accel_sigmas = 1.5 is out of range: must be in [2, 100]"},
      {R"({"analysis": {"accel_sigmas": 101}})", "analysis.accel_sigmas = 101"},
      {R"({"analysis": {"accel_ratio": 1}})", "analysis.accel_ratio = 1 is out of range: must be in (1, 1000]"},
      {R"({"analysis": {"accel_ratio": 1001}})", "analysis.accel_ratio = 1001"},
      {R"({"name": ""})", "name = \"\" is not allowed"},
      {R"({"name": "my run"})", "name = \"my run\" is not allowed"},
      {R"({"name": "a/b"})", "name = \"a/b\" is not allowed"},
      {R"({"name": ".."})", "name = \"..\" is not allowed"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.json);
    EXPECT_THAT(parse_error(c.json), AllOf(HasSubstr("scene.json: "), HasSubstr(c.key)));
  }
}

TEST(SceneIo, BoundariesAreAccepted) {
  const Scene s = ratchet::parse_scene(R"({
    "name": "A-z_0.9",
    "particles": {"count": 1, "radius_sd": 0, "radius_min": 1, "radius_max": 20, "initial_solid_fraction": 0.7},
    "contact": {"kt_over_kn": 0, "mu": 10, "inv_gamma_n": 0, "inv_gamma_t": 0, "inv_gamma_b": 0},
    "walls": {"mass_rows": 1e6, "damping_ratio": 0},
    "loading": {"p0": 0.1, "delta_sigma": 4, "cycles": 10000000},
    "integration": {"dt_fraction": 1, "skin": 5, "threads": 256},
    "output": {"series_per_cycle": 100000, "checkpoint_every": 1000000},
    "analysis": {"samples_per_cycle": 16, "accel_sigmas": 2, "accel_ratio": 1000}
  })");
  EXPECT_EQ(s.contact.inv_gamma_n, 0.0);
  EXPECT_EQ(s.loading.cycles, 10000000);
}

TEST(SceneIo, ValidateRejectsNonFiniteValuesSetInCode) {
  Scene s;
  ratchet::validate(s);
  s.loading.t0 = std::nan("");
  EXPECT_THROW(ratchet::validate(s), SceneError);
  s = Scene{};
  s.contact.inv_gamma_n = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ratchet::validate(s), SceneError);
}

// ------------------------------------------------------------- overrides

TEST(SceneIo, OverrideSetsValues) {
  Scene s;
  ratchet::apply_override(s, "integration.integrator=verlet");
  ratchet::apply_override(s, "contact.tangential=\"objective\"");
  ratchet::apply_override(s, "loading.delta_sigma=0.35");
  ratchet::apply_override(s, " loading.cycles = 100 ");
  ratchet::apply_override(s, "output.fields=true");
  ratchet::apply_override(s, "name=foo");
  ratchet::apply_override(s, "particles={\"count\": 50}");  // a section object merges into the section
  EXPECT_EQ(s.integration.integrator, Integrator::verlet);
  EXPECT_EQ(s.contact.tangential, TangentialLaw::objective);
  EXPECT_EQ(s.loading.delta_sigma, 0.35);
  EXPECT_EQ(s.loading.cycles, 100);
  EXPECT_TRUE(s.output.fields);
  EXPECT_EQ(s.name, "foo");
  EXPECT_EQ(s.particles.count, 50);
  EXPECT_EQ(s.particles.radius_mean, Scene{}.particles.radius_mean);
}

TEST(SceneIo, OverrideErrors) {
  Scene s;
  const std::string before = ratchet::scene_to_json(s);
  EXPECT_THAT(override_error(s, "loading.delta_sgma=0.3"),
              AllOf(HasSubstr("--set 'loading.delta_sgma=0.3': unknown key 'loading.delta_sgma'"),
                    HasSubstr("did you mean 'delta_sigma'?")));
  EXPECT_EQ(override_error(s, "loading.delta_sigma=-0.1"),
            "--set 'loading.delta_sigma=-0.1': loading.delta_sigma = -0.1 is out of range: must be in [0, 4]");
  EXPECT_THAT(override_error(s, "particles.count=many"),
              HasSubstr("--set 'particles.count=many': particles.count = \"many\" has the wrong type"));
  EXPECT_THAT(override_error(s, "integration.integrator=rk4"),
              HasSubstr("integration.integrator = \"rk4\" is not allowed"));
  EXPECT_THAT(override_error(s, "nosection.key=1"), HasSubstr("unknown top-level key 'nosection'"));
  EXPECT_THAT(override_error(s, "loading.delta_sigma"), HasSubstr("expected section.key=value"));
  EXPECT_THAT(override_error(s, "loading..p0=1"), HasSubstr("malformed key 'loading..p0'"));
  EXPECT_THAT(override_error(s, "=1"), HasSubstr("malformed key"));
  EXPECT_THAT(override_error(s, "name=my run"), HasSubstr("name = \"my run\" is not allowed"));
  EXPECT_THAT(override_error(s, "loading.t0=1e400"), HasSubstr("--set 'loading.t0=1e400'"));
  // A failed override leaves the scene as it was.
  EXPECT_EQ(ratchet::scene_to_json(s), before);
}

// ----------------------------------------------------------------- files

TEST(SceneIo, LoadMissingFileNamesPathAndReason) {
  try {
    ratchet::load_scene("/nonexistent/dir/scene.json");
    FAIL() << "no SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("/nonexistent/dir/scene.json"), HasSubstr("No such file or directory")));
  }
}

TEST(SceneIo, LoadFileUsesPathAsOrigin) {
  TempDir dir;
  const fs::path file = dir.path() / "bad.json";
  write_text(file, R"({"loading": {"delta_sigma": 9}})");
  try {
    ratchet::load_scene(file.string());
    FAIL() << "no SceneError";
  } catch (const SceneError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string() + ": loading.delta_sigma = 9 is out of range"));
  }
}

TEST(SceneIo, LoadResolvesRelativePackingAgainstSceneDirectory) {
  TempDir dir;
  fs::create_directories(dir.path() / "scenes");
  write_text(dir.path() / "scenes" / "a.json", R"({"particles": {"packing": "../packings/p.txt"}})");
  write_text(dir.path() / "scenes" / "b.json", R"({"particles": {"packing": "/abs/p.txt"}})");
  write_text(dir.path() / "scenes" / "c.json", R"({})");
  const fs::path expected = (fs::absolute(dir.path()) / "packings" / "p.txt").lexically_normal();
  EXPECT_EQ(ratchet::load_scene((dir.path() / "scenes" / "a.json").string()).particles.packing, expected.string());
  EXPECT_EQ(ratchet::load_scene((dir.path() / "scenes" / "b.json").string()).particles.packing, "/abs/p.txt");
  EXPECT_EQ(ratchet::load_scene((dir.path() / "scenes" / "c.json").string()).particles.packing, "");
}

// Every shipped scene must load. There may be none yet: then nothing to check.
TEST(SceneIo, AssetScenesParse) {
  const fs::path dir = fs::path(RATCHET_SOURCE_DIR) / "assets" / "scenes";
  std::vector<fs::path> files;
  if (fs::is_directory(dir)) {
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    try {
      const Scene s = ratchet::load_scene(file.string());
      EXPECT_EQ(ratchet::scene_to_json(ratchet::parse_scene(ratchet::scene_to_json(s))),
                ratchet::scene_to_json(s))
          << file;
    } catch (const SceneError& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

TEST(SceneIo, FindSceneTakesFilesOrShippedNames) {
  const std::string assets = std::string(RATCHET_SOURCE_DIR) + "/assets";
  const std::string p = ratchet::find_scene("ratcheting", assets);
  EXPECT_NE(p.find("scenes/ratcheting.json"), std::string::npos) << p;
  EXPECT_TRUE(ratchet::looks_like_scene_text(p));
  EXPECT_FALSE(ratchet::looks_like_scene_text(assets + "/golden/input/checkpoint.bin"));
  try {
    ratchet::find_scene("no_such_scene", assets);
    FAIL() << "no error";
  } catch (const ratchet::SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("shipped: base_n400 collapse n400 ratcheting shakedown two_disks vortex_cells"),
              std::string::npos)
        << e.what();
  }
}

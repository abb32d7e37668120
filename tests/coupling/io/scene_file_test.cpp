// The scene file: defaults, overrides, and every refused value naming its key.
#include "coupling/io/scene_file.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace gouge {
namespace {

std::string refusal(const std::string& toml, const std::vector<std::string>& sets = {}) {
  try {
    parse_scene(toml, sets);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SceneFile, DefaultsAreThePapers) {
  const Scene s = parse_scene("");
  EXPECT_DOUBLE_EQ(s.dem.sample.law.kn, 1.0);
  EXPECT_DOUBLE_EQ(s.dem.sample.law.kt, 0.5);
  EXPECT_DOUBLE_EQ(s.dem.sample.law.gamma_n, 0.5);
  EXPECT_DOUBLE_EQ(s.dem.sample.law.mu_g, 0.5);
  EXPECT_DOUBLE_EQ(s.dem.sample.layer.length, 96.0);
  EXPECT_DOUBLE_EQ(s.laws.friction.mu_qs, 0.258);
  EXPECT_DOUBLE_EQ(s.laws.dilatancy.b, 0.85);
  EXPECT_DOUBLE_EQ(*s.dem.loading.wall_velocity, 1e-3);
}

TEST(SceneFile, OverridesAndRoundTrip) {
  const Scene s =
      parse_scene("[loading]\nnormal_stress = 1e-4\nwall_velocity = 1e-3\n",
                  {"loading.normal_stress=1e-3", "walls.spacing=touching", "model.top.wall_condition=neumann"});
  EXPECT_DOUBLE_EQ(s.dem.loading.normal_stress, 1e-3);
  EXPECT_TRUE(s.dem.sample.walls.touching);
  EXPECT_EQ(s.model.top.kind, continuum::WallKind::neumann);
  EXPECT_EQ(s.model.bottom.kind, continuum::WallKind::dirichlet);
  // The effective scene parses back to the same scene.
  EXPECT_EQ(to_toml(parse_scene(to_toml(s))), to_toml(s));
}

TEST(SceneFile, AnOverriddenNumberIsTheNumberTomlReads) {
  // --set values in the plain decimal float form skip the TOML parse (sweeps set thousands);
  // every value must come out as the same double as written in a TOML file, and other forms
  // (integers, '_' separators, an underflow, a leading zero TOML refuses) keep TOML's reading.
  for (const std::string value : {"0.03", "0.030000000000000002", "1e-4", "2.5E-3", "0.010000000000000002", "7.5e-3",
                                  "1e-320", "+0.0625", "0.000_1"}) {
    const Scene from_file = parse_scene("[loading]\nnormal_stress = " + value + "\n");
    const Scene overridden = parse_scene("", {"loading.normal_stress=" + value});
    EXPECT_EQ(overridden.dem.loading.normal_stress, from_file.dem.loading.normal_stress) << value;
  }
  for (const std::string value : {"96.0", "96.00000000000001", "1e2", "48", "1_000.5"}) {  // an integer too
    const Scene from_file = parse_scene("[layer]\nthickness = " + value + "\n");
    const Scene overridden = parse_scene("", {"layer.thickness=" + value});
    EXPECT_EQ(overridden.dem.sample.layer.thickness, from_file.dem.sample.layer.thickness) << value;
  }
  EXPECT_THROW(parse_scene("", {"loading.normal_stress=01.5"}), std::invalid_argument);
}

TEST(SceneFile, EveryKeySurvivesTheRoundTrip) {
  // Each numeric key, set in turn to 1.1 x its default (or 0.9 x when that is refused): after
  // to_toml and a parse back it holds the new value (a key that to_toml dropped, or wrote from
  // the wrong field, would come back at its default).
  // The keys come from docs/scene.md, not from to_toml itself: a documented key missing from
  // the effective scene fails, unless it is one of the alternatives that to_toml writes in
  // another form (restitution as gamma_n, I or tau/N as the resolved loading, the wall keys
  // per wall under model.bottom / model.top).
  const std::string defaults = to_toml(parse_scene(""));
  const toml::table base = toml::parse(defaults);
  const std::vector<std::string> alternatives = {
      "grains.restitution",  "loading.inertial_number", "loading.stress_ratio",      "model.wall_condition",
      "model.wall_fluidity", "model.wall_friction",     "model.wall_fluidity_ratio", "model.robin_length"};
  std::ifstream doc(std::string(GOUGE_SOURCE_DIR) + "/docs/scene.md");
  ASSERT_TRUE(doc) << "docs/scene.md not found";
  std::vector<std::string> paths;
  const std::regex row(R"(^\| ([a-z_]+(\.[a-z_]+)+) \|)");
  for (std::string line; std::getline(doc, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    const std::string key = m[1];
    if (std::find(alternatives.begin(), alternatives.end(), key) != alternatives.end()) continue;
    ASSERT_TRUE(base.at_path(key)) << key << " (docs/scene.md) is missing from the effective scene";
    if (base.at_path(key).is_number()) paths.push_back(key);
  }
  ASSERT_GE(paths.size(), 40u);
  int checked = 0;
  for (const std::string& path : paths) {
    const double value = base.at_path(path).value<double>().value_or(0.0);
    const bool integer = base.at_path(path).is_integer();
    for (double factor : {1.1, 0.9}) {
      double changed = value == 0.0 ? 0.01 : value * factor;
      if (integer) changed = std::max(value + 1.0, std::round(changed));
      std::ostringstream set;
      set.precision(17);
      set << path << "=" << changed;
      std::string text = set.str();
      if (integer) text = path + "=" + std::to_string(static_cast<long long>(changed));
      Scene once;
      try {
        once = parse_scene("", {text});
      } catch (const std::invalid_argument&) {
        continue;  // outside its range (or tied to another key): try the other factor
      }
      const toml::table back = toml::parse(to_toml(parse_scene(to_toml(once))));
      const auto read = back.at_path(path).value<double>();
      ASSERT_TRUE(read.has_value()) << path << " is missing after the round trip";
      EXPECT_NEAR(*read, changed, 1e-12 * std::abs(changed)) << path;
      ++checked;
      break;
    }
  }
  std::printf("round trip: %d of %zu numeric keys changed and read back\n", checked, paths.size());
  EXPECT_GE(checked, 40) << "keys exercised: " << checked << " of " << paths.size();
}

TEST(SceneFile, RestitutionParameterisation) {
  const Scene s = parse_scene("[grains]\nrestitution = 0.3\nallow_attraction = true\n");
  EXPECT_NEAR(s.dem.sample.law.gamma_n, 1.0, 0.02);  // e = 0.3 <-> gamma_n ~ 1 (Eq. 1 as written)
  EXPECT_NE(refusal("[grains]\nrestitution = 0.3\ngamma_n = 0.5\n").find("grains.restitution"), std::string::npos);
  EXPECT_NE(refusal("[grains]\nrestitution = 1.5\n").find("grains.restitution"), std::string::npos);
}

TEST(SceneFile, BadInputIsRefusedWithTheKeyNamed) {
  const std::pair<std::string, std::string> cases[] = {
      {"[loading]\nnormal_stress = -1e-4\nwall_velocity = 1e-3\n", "loading.normal_stress"},
      {"[loading]\nmode = \"rate\"\nwall_velocity = 1e-3\nstress_ratio = 0.3\n", "loading.stress_ratio"},
      {"[loading]\nmode = \"stress\"\nwall_velocity = 1e-3\nstress_ratio = 0.3\n", "loading.wall_velocity"},
      {"[loading]\nwall_velocity = 1e-3\ninertial_number = 1e-2\n",
       "loading.wall_velocity and loading.inertial_number"},
      {"[run]\nstrain = 0\n", "run.strain"},
      {"[run]\nstrain = -3\n", "run.strain"},
      {"[grains]\nsize_spread = 1.0\n", "grains.size_spread"},
      {"[run]\ntime_step = 2.0\n", "run.time_step"},
      {"[grains]\nfoo = 1\n", "unknown key grains.foo"},
      {"[nonsense]\n", "unknown key nonsense"},
      {"[walls]\nspacing = \"rough\"\n", "walls.spacing"},
      {"[loading]\nmode = \"shear\"\n", "loading.mode"},
      {"[grains]\nkn = \"stiff\"\n", "grains.kn: expected a number"},
      {"[model]\ncells = 2\n", "model.cells"},
      {"[model]\nnonlocal_amplitude = -1\n", "model.nonlocal_amplitude"},
      {"[model]\nrelative_tolerance = 0\n", "model.relative_tolerance"},
      {"[model]\nkind = \"magic\"\n", "model.kind"},
      {"[laws]\nmu_qs = -0.1\n", "laws.mu_qs"},
      {"a = [", "TOML syntax error"},
  };
  for (const auto& [toml, key] : cases) {
    const std::string message = refusal(toml);
    EXPECT_NE(message.find(key), std::string::npos) << "scene:\n" << toml << "\nmessage: " << message;
  }
  // The message also gives the allowed range.
  EXPECT_NE(refusal("[run]\ntime_step = 2.0\n").find("stability bound"), std::string::npos);
  EXPECT_NE(refusal("[grains]\nsize_spread = 1.0\n").find("[0, 1)"), std::string::npos);
  EXPECT_NE(refusal("", {"loading.normal_stress"}).find("key=value"), std::string::npos);
}

TEST(SceneFile, DefaultsNeverRefuseAValidSceneAndAreNamedAsDefaults) {
  // H = 12: a fixed 6 d wall exclusion would not be below H/2; the default scales as min(6, H/4).
  EXPECT_EQ(refusal("[layer]\nthickness = 12\n"), "");
  EXPECT_DOUBLE_EQ(parse_scene("[layer]\nthickness = 12\n", {}).dem.run.wall_exclusion, 3.0);
  EXPECT_DOUBLE_EQ(parse_scene("", {}).dem.run.wall_exclusion, 6.0);
  // A value the user wrote is refused plainly; one the user did not write is called a default.
  const std::string written = refusal("[layer]\nthickness = 12\n[run]\nwall_exclusion = 6\n");
  EXPECT_NE(written.find("run.wall_exclusion"), std::string::npos) << written;
  EXPECT_EQ(written.find("default"), std::string::npos) << written;
  const std::string defaulted = refusal("[grains]\nsize_spread = 0.6\n");  // the default 1.0 spacing leaks then
  EXPECT_NE(defaulted.find("walls.spacing"), std::string::npos) << defaulted;
  EXPECT_NE(defaulted.find("this is its default"), std::string::npos) << defaulted;
}

TEST(SceneFile, NonFiniteNumbersAreRefusedNamingTheKey) {
  for (const char* value : {"inf", "-inf", "nan"})
    for (const char* key :
         {"grains.size_width", "model.residual_tolerance", "model.nonlocal_amplitude", "run.strain"}) {
      const std::string message = refusal("", {std::string(key) + "=" + value});
      EXPECT_NE(message.find(key), std::string::npos) << key << "=" << value << ": " << message;
      EXPECT_NE(message.find("finite"), std::string::npos) << key << "=" << value << ": " << message;
    }
}

}  // namespace
}  // namespace gouge

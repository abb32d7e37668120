// The scene file: defaults, overrides, and every refused value naming its key.
#include "coupling/scene_file.hpp"

#include <gtest/gtest.h>

#include <string>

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

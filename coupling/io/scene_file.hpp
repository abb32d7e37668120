#pragma once
// The scene file (TOML) of the user contract: parsing with unknown-key and type checks,
// `--set key=value` overrides, validation, and the effective scene written back as TOML.
#include <memory>
#include <string>
#include <vector>

#include "continuum/laws.hpp"
#include "continuum/model_spec.hpp"
#include "dem/scene.hpp"

namespace gouge {

struct Scene {
  dem::DemScene dem;
  continuum::Laws laws;
  continuum::ModelSpec model;
};

/// Parse TOML text (with overrides "a.b=value" applied first) and validate everything.
/// Throws std::invalid_argument naming the key for unknown keys, wrong types, bad ranges.
Scene parse_scene(const std::string& toml_text, const std::vector<std::string>& overrides = {},
                  const std::string& source = "scene");
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

/// A scene's TOML parsed once; each with() applies `--set` overrides to a copy and validates it
/// (sweeps over many points parse the text once). Thread-safe: with() is const.
class SceneTemplate {
 public:
  explicit SceneTemplate(const std::string& toml_text, const std::string& source = "scene");
  Scene with(const std::vector<std::string>& overrides) const;

 private:
  struct Table;
  std::shared_ptr<const Table> table_;
};

/// The full effective scene (all defaults filled in) as TOML.
std::string to_toml(const Scene& scene);

/// Replace the [laws] of a scene by those of a fit file (its [laws] table; *_ci95 keys ignored).
void apply_fit_file(Scene& scene, const std::string& fit_path);
/// Only the fit file's [model] (A, alpha, wall fluidity ratios), the scene's laws kept.
void apply_fit_model(Scene& scene, const std::string& fit_path);

}  // namespace gouge

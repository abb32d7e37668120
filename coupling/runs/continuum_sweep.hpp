#pragma once
// Many steady continuum solves of one scene over a grid of `--set` values, in-process and on
// several threads: what `gouge.sweep` calls from Python and `gouge bench sweep` times.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "continuum/model_spec.hpp"
#include "coupling/io/scene_file.hpp"

namespace gouge {

/// One axis of the grid: a scene key and its values as TOML literals ("1e-3", "\"stress\"").
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// Results over the outer product of the axes, first axis slowest (C order).
struct ContinuumSweep {
  std::vector<std::size_t> shape;
  std::vector<double> friction, inertial_number, wall_velocity, porosity, thickness, band_fraction, cpu_seconds;
  std::vector<std::string> state, model;
};

/// threads: 0 picks the hardware's count. `common` overrides apply to every point before the
/// axes' values, `adjust` (if set) to every point's scene after them (e.g. fitted laws).
/// Throws std::invalid_argument naming the key of the first grid point whose scene is refused
/// (before any solve runs).
ContinuumSweep sweep_continuum(const SceneTemplate& scene, const std::vector<SweepAxis>& axes,
                               std::optional<continuum::ModelKind> model, int threads,
                               const std::vector<std::string>& common = {},
                               const std::function<void(Scene&)>& adjust = {});

}  // namespace gouge

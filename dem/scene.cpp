#include "dem/scene.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "common/units.hpp"

namespace gouge::dem {

namespace {
[[noreturn]] void refuse(std::string_view key, double value, std::string_view range) {
  std::ostringstream msg;
  msg << key << " = " << value << ": allowed range " << range;
  throw std::invalid_argument(msg.str());
}
// Keys and ranges as views: a scene that passes builds no message (sweeps validate every point).
void require(bool ok, std::string_view key, double value, std::string_view range) {
  if (!ok || std::isnan(value)) refuse(key, value, range);
}
}  // namespace

double default_wall_exclusion(double thickness) { return std::min(6.0, 0.25 * thickness); }

void reset_run_control(RunSpec& run) {
  const RunSpec defaults;
  run.strain = defaults.strain;
  run.max_strain = defaults.max_strain;
  run.until_steady = defaults.until_steady;
  run.checkpoint_every = defaults.checkpoint_every;
  run.max_overlap = defaults.max_overlap;
  run.max_time = defaults.max_time;
  run.steady_drift_z = defaults.steady_drift_z;
  run.steady_min_samples = defaults.steady_min_samples;
}

void resolve_defaults(DemScene& scene) {
  if (scene.run.wall_exclusion < 0) scene.run.wall_exclusion = default_wall_exclusion(scene.sample.layer.thickness);
}

double leak_free_wall_spacing(const SizeDistribution& sizes) { return 1.9 * sizes.smallest(); }

void validate(const DemScene& scene) {
  const auto& law = scene.sample.law;
  require(law.kn > 0, "grains.kn", law.kn, "> 0");
  require(law.kt >= 0, "grains.kt", law.kt, ">= 0");
  require(law.gamma_n >= 0, "grains.gamma_n", law.gamma_n, ">= 0");
  require(law.gamma_t >= 0, "grains.gamma_t", law.gamma_t, ">= 0");
  require(law.mu_g >= 0, "grains.mu_g", law.mu_g, ">= 0");
  const auto& sizes = scene.sample.sizes;
  require(sizes.spread >= 0 && sizes.spread < 1, "grains.size_spread", sizes.spread, "[0, 1)");
  // Wider than 10 the clipped Gaussian is uniform to 1%, and drawing it by redrawing slows down
  // without bound (inf never ends).
  require(sizes.width > 0 && sizes.width <= 10, "grains.size_width", sizes.width, "(0, 10]");
  const auto& layer = scene.sample.layer;
  require(layer.length >= 4 && std::isfinite(layer.length), "layer.length", layer.length, "[4, inf)");
  require(layer.thickness >= 4 && std::isfinite(layer.thickness), "layer.thickness", layer.thickness, "[4, inf)");
  const auto& walls = scene.sample.walls;
  if (!walls.touching) {
    const double widest = leak_free_wall_spacing(sizes);
    if (!(walls.spacing >= 0.5 && walls.spacing <= widest)) {
      std::ostringstream range;
      range << "[0.5, " << widest
            << "] or \"touching\" (wider gaps between wall grains let grains of d_min = " << sizes.smallest()
            << " leak out)";
      refuse("walls.spacing", walls.spacing, range.str());
    }
  }
  require(scene.sample.preparation_stress > 0 && scene.sample.preparation_stress <= 1e-2, "layer.preparation_stress",
          scene.sample.preparation_stress, "(0, 1e-2]");
  require(scene.sample.preshear_strain >= 0 && scene.sample.preshear_strain <= 100, "layer.preshear_strain",
          scene.sample.preshear_strain, "[0, 100]");
  require(scene.sample.preshear_inertial_number > 0 && scene.sample.preshear_inertial_number <= 0.3,
          "layer.preshear_inertial_number", scene.sample.preshear_inertial_number, "(0, 0.3]");
  const double slow = scene.sample.preshear_slow_inertial_number;
  require(slow == 0 || (slow >= 1e-5 && slow <= scene.sample.preshear_inertial_number),
          "layer.preshear_slow_inertial_number", slow,
          "0 (no slow pre-shear) or [1e-5, layer.preshear_inertial_number] (below 1e-5 it takes > 1e8 steps)");
  require(scene.sample.preshear_slow_strain >= 0 && scene.sample.preshear_slow_strain <= 10,
          "layer.preshear_slow_strain", scene.sample.preshear_slow_strain, "[0, 10]");

  const auto& load = scene.loading;
  require(load.normal_stress > 0 && load.normal_stress <= 1e-1, "loading.normal_stress", load.normal_stress,
          "(0, 0.1]");
  if (load.mode == LoadingMode::rate) {
    if (load.stress_ratio) refuse("loading.stress_ratio", *load.stress_ratio, "not allowed with mode = \"rate\"");
    if (load.wall_velocity && load.inertial_number)
      throw std::invalid_argument(
          "loading.wall_velocity and loading.inertial_number: give exactly one of them for mode = \"rate\"");
    if (!load.wall_velocity && !load.inertial_number)
      throw std::invalid_argument(
          "loading.wall_velocity: missing; mode = \"rate\" needs wall_velocity or inertial_number");
    if (load.wall_velocity)
      require(*load.wall_velocity > 0 && *load.wall_velocity <= 0.1, "loading.wall_velocity", *load.wall_velocity,
              "(0, 0.1]");
    if (load.inertial_number)
      require(*load.inertial_number > 0 && *load.inertial_number <= 1.0, "loading.inertial_number",
              *load.inertial_number, "(0, 1]");
  } else {
    if (load.wall_velocity) refuse("loading.wall_velocity", *load.wall_velocity, "not allowed with mode = \"stress\"");
    if (load.inertial_number)
      refuse("loading.inertial_number", *load.inertial_number, "not allowed with mode = \"stress\"");
    if (!load.stress_ratio) throw std::invalid_argument("loading.stress_ratio: missing; mode = \"stress\" needs it");
    require(*load.stress_ratio >= 0 && *load.stress_ratio <= 2.0, "loading.stress_ratio", *load.stress_ratio, "[0, 2]");
  }
  const auto& run = scene.run;
  require(run.strain > 0 && std::isfinite(run.strain), "run.strain", run.strain, "(0, inf)");
  require(run.checkpoint_every > 0, "run.checkpoint_every", run.checkpoint_every, "> 0");
  require(run.skin > 0 && run.skin <= 2.0, "run.skin", run.skin, "(0, 2]");
  require(run.sample_every > 0 && run.sample_every <= 1.0, "run.sample_every", run.sample_every, "(0, 1]");
  require(run.snapshot_every > 0, "run.snapshot_every", run.snapshot_every, "> 0");
  require(run.samples_per_block >= 1, "run.samples_per_block", static_cast<double>(run.samples_per_block), ">= 1");
  const double exclusion = run.wall_exclusion < 0 ? default_wall_exclusion(layer.thickness) : run.wall_exclusion;
  require(2 * exclusion < layer.thickness, "run.wall_exclusion", exclusion, "[0, thickness/2)");
  require(run.max_overlap > 0 && run.max_overlap < 0.5, "run.max_overlap", run.max_overlap, "(0, 0.5)");
  require(run.stop_inertial_number > 0, "run.stop_inertial_number", run.stop_inertial_number, "> 0");
  require(run.stop_window > 0, "run.stop_window", run.stop_window, "> 0");
  require(run.max_time >= 0, "run.max_time", run.max_time, ">= 0 (0: no limit)");
  require(std::isfinite(run.initial_velocity), "run.initial_velocity", run.initial_velocity,
          "finite (< 0: the imposed V)");
  require(run.initial_inertial_number >= 0 && run.initial_inertial_number <= 1.0, "run.initial_inertial_number",
          run.initial_inertial_number, "[0, 1] (0: use run.initial_velocity)");
  require(run.initial_inertial_number == 0.0 || run.initial_velocity < 0, "run.initial_inertial_number",
          run.initial_inertial_number, "0 when run.initial_velocity >= 0 is set (give one of the two)");
  require(run.steady_drift_z > 0 && run.steady_drift_z <= 100, "run.steady_drift_z", run.steady_drift_z, "(0, 100]");
  require(run.steady_min_samples >= 1 && run.steady_min_samples <= 1e6, "run.steady_min_samples",
          run.steady_min_samples, "[1, 1e6]");
  require(run.max_strain == 0.0 || (run.max_strain >= run.strain && std::isfinite(run.max_strain)), "run.max_strain",
          run.max_strain, "0 (4 run.strain) or [run.strain, inf)");
  require(run.trajectory_every >= 0, "run.trajectory_every", run.trajectory_every, ">= 0 (0: none)");
  const double smallest_mass = units::disk_mass(sizes.smallest());
  const double bound = stable_time_step(law, smallest_mass);
  if (run.time_step != 0.0 && !(run.time_step > 0 && run.time_step <= bound)) {
    std::ostringstream range;
    range << "(0, " << bound << "] (velocity-Verlet stability bound for d_min = " << sizes.smallest() << ")";
    refuse("run.time_step", run.time_step, range.str());
  }
}

double resolved_wall_velocity(const LoadingSpec& loading, double thickness) {
  if (loading.wall_velocity) return *loading.wall_velocity;
  if (loading.inertial_number)
    return units::wall_velocity_for(*loading.inertial_number, thickness, loading.normal_stress);
  return 0.0;
}

Loading resolved_loading(const LoadingSpec& spec, double thickness) {
  Loading l;
  l.mode = spec.mode;
  l.normal_stress = spec.normal_stress;
  if (spec.mode == LoadingMode::rate) {
    l.wall_velocity = resolved_wall_velocity(spec, thickness);
  } else {
    l.wall_velocity = 0.0;
    l.shear_stress = spec.stress_ratio.value_or(0.0) * spec.normal_stress;
  }
  return l;
}

double scene_time_step(const DemScene& scene) {
  if (scene.run.time_step > 0) return scene.run.time_step;
  return default_time_step(scene.sample.law, units::disk_mass(scene.sample.sizes.smallest()));
}

}  // namespace gouge::dem

#pragma once
// A DEM scene: everything that defines one shear run. Defaults are the paper's (Table 1,
// Sect. 2) and ../docs/scene.md lists each key. validate() refuses every value outside its
// allowed range with std::invalid_argument naming the scene key.
#include <cstdint>
#include <optional>
#include <string>

#include "dem/contact_law.hpp"
#include "dem/size_distribution.hpp"
#include "dem/system.hpp"
#include "dem/walls.hpp"

namespace gouge::dem {

struct LayerSpec {
  double length = 96.0;     ///< L
  double thickness = 96.0;  ///< H at preparation (wall line to wall line)
};

/// What the sample is made of; it keys the cache of prepared samples.
struct SampleSpec {
  LinearSpringDashpot law;
  SizeDistribution sizes;
  LayerSpec layer;
  WallSpec walls;
  std::uint64_t seed = 1;
  double preparation_stress = 1e-4;  ///< N during compaction and pre-shear
  double preshear_strain = 2.0;      ///< strain of the pre-shear that ends preparation (0: none)
  double preshear_inertial_number = 1e-2;
  /// Then the slow pre-shear that brings the sample to the dense, quasistatic state (the paper
  /// pre-shears at V = 1e-6): the rate falls geometrically from preshear_inertial_number to
  /// this I over the first 60% of preshear_slow_strain and stays there for the rest (0: none).
  double preshear_slow_inertial_number = 1e-3;
  double preshear_slow_strain = 0.5;
};

struct LoadingSpec {
  LoadingMode mode = LoadingMode::rate;
  double normal_stress = 1e-4;
  std::optional<double> wall_velocity;    ///< rate: V
  std::optional<double> inertial_number;  ///< rate: sets V = I sqrt(N/rho) H instead
  std::optional<double> stress_ratio;     ///< stress: tau / N
};

struct RunSpec {
  double strain = 10.0;           ///< total shear strain
  double checkpoint_every = 1.0;  ///< strain between checkpoints (and result-file rewrites)
  double time_step = 0.0;         ///< 0: default_time_step()
  double skin = 0.3;              ///< Verlet skin, d
  double sample_every = 0.005;    ///< strain between samples (RBC); SBC samples every 0.5 t_inertial
  double snapshot_every = 0.25;   ///< strain between stored instantaneous profiles
  std::size_t samples_per_block = 20;
  /// d excluded near each wall from the global porosity; < 0 (the default): min(6, H/4), so
  /// that the default suits every layer thickness (resolved by resolve_defaults).
  double wall_exclusion = -1.0;
  /// Blow-up threshold on delta / (R_i + R_j). Not a physical limit: single collisions in rapid
  /// SBC flow at N = 1e-3 reach 5% (measured 5.1% at H = 96, mu = 0.38, I = 0.1) and the run
  /// goes on normally, while an unstable integration passes 20% within a few steps.
  double max_overlap = 0.2;
  double stop_inertial_number = 1e-5;  ///< SBC: flow has stopped below this mean I ...
  double stop_window = 20.0;           ///< ... over this many inertial times d sqrt(rho/N)
  double max_time = 0.0;               ///< 0: no limit; else stop (state transient) at this time
  double trajectory_every = 0.0;       ///< strain between trajectory frames; 0: none
  /// Free grains start with the linear profile v_x = V y / H of this wall velocity (RBC: the
  /// imposed V when negative, the default). Starting from rest instead (0) costs a momentum
  /// diffusion transient of ~H^2 / (N dmu/dgammadot / rho), tens of strains at I = 0.1.
  double initial_velocity = -1.0;
  /// When > 0, the start profile's wall velocity instead comes from this inertial number,
  /// V = I sqrt(N / rho) H / d (Eq. 3 at the settled thickness): a stress-controlled run can
  /// then start near its expected rate, at any thickness, without a momentum-diffusion transient.
  double initial_inertial_number = 0.0;
  /// Steady-state verdict (steady_state.hpp): the largest |z| of the half-against-half drift
  /// test, and the fewest independent samples of each headline quantity after the cut.
  double steady_drift_z = 3.0;
  double steady_min_samples = 20.0;
  /// When true, a run that reaches run.strain without being steady goes on in chunks of
  /// run.strain / 2 until it is steady or reaches run.max_strain (state transient there).
  bool until_steady = false;
  double max_strain = 0.0;  ///< 0: 4 run.strain (used only with until_steady)
  /// The strain at which the run ends unless it is steady before: run.max_strain, or 4 run.strain.
  double strain_cap() const { return max_strain > 0 ? max_strain : 4.0 * strain; }
};

/// The keys that only steer a run (its length, guards, output cadence, verdict): they may change
/// on resume, and replicates of one physical scene may differ in them.
void reset_run_control(RunSpec& run);

struct DemScene {
  SampleSpec sample;
  LoadingSpec loading;
  RunSpec run;
};

/// Fill the defaults that depend on other keys (run.wall_exclusion from the thickness).
void resolve_defaults(DemScene& scene);

/// The default run.wall_exclusion for a layer of thickness H: min(6, H/4) d.
double default_wall_exclusion(double thickness);

/// Largest walls.spacing that no grain can leak through: the gap between the two smallest wall
/// grains stays 5% below the smallest free grain's diameter, 1.9 (1 - s) (1.52 for s = 0.2).
double leak_free_wall_spacing(const SizeDistribution& sizes);

/// Throws std::invalid_argument("key = value: allowed range ...") for the first bad value.
void validate(const DemScene& scene);

/// Wall velocity of the scene at thickness H (from V or from I via Eq. 3).
double resolved_wall_velocity(const LoadingSpec& loading, double thickness);
Loading resolved_loading(const LoadingSpec& loading, double thickness);

/// Time step of the scene: run.time_step, or the default for the smallest grain.
double scene_time_step(const DemScene& scene);

}  // namespace gouge::dem

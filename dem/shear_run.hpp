#pragma once
// A shear run: the prepared sample under RBC or SBC, sampled at fixed intervals, until the
// strain target, a flow stop (SBC), or the time limit. The run holds everything a checkpoint
// needs; observers (output, checkpoints, progress) are called at fixed points and never change
// it, so a resumed run repeats an unbroken one bit for bit on one thread.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "dem/measurements.hpp"
#include "dem/scene.hpp"
#include "dem/system.hpp"

namespace gouge::dem {

enum class RunState { running, steady, stopped, transient, failed };
const char* to_string(RunState state);

/// Sums of slab quantities over the samples of one block. Slabs move with the walls (see
/// SlabGrid), so the solid area is summed as a fraction of each sample's slab area.
struct ProfileBlock {
  std::size_t samples = 0;
  std::vector<double> solid_fraction, free_area, area_velocity, stress_xy, stress_yy;
};

struct Snapshots {
  std::vector<double> time;
  std::vector<std::vector<double>> velocity_x, porosity;
};

struct ShearRun {
  DemScene scene;
  System system;
  SlabGrid grid;                      ///< the slab count; placed between the walls at each sample
  double thickness0 = 0.0;            ///< H when shear started (strain = displacement / H0)
  std::uint64_t sample_interval = 1;  ///< steps between samples
  std::uint64_t next_sample_step = 0;
  double next_checkpoint_strain = 0.0;
  double next_trajectory_strain = 0.0;
  std::vector<SeriesSample> series;
  std::vector<ProfileBlock> blocks;  ///< the last one may be partial
  Snapshots snapshots;
  RunState state = RunState::running;
  double stop_time = 0.0, stop_strain = 0.0;
  double cpu_seconds = 0.0, wall_seconds = 0.0;  ///< of the shear run itself, over all resumes
  std::uint64_t checkpoints = 0;
  std::uint64_t trajectory_frames = 0;  ///< frames handed to the observer so far

  double strain() const { return system.top.displacement_x / thickness0; }
};

/// Numerical blow-up: NaN positions or overlap above run.max_overlap.
struct BlowUp : std::runtime_error {
  std::uint64_t step;
  BlowUp(const std::string& what, std::uint64_t at) : std::runtime_error(what), step(at) {}
};

/// Observers of a run, called by run_shear. Default implementations do nothing.
struct RunObserver {
  virtual ~RunObserver() = default;
  virtual void sampled(const ShearRun&) {}
  virtual void snapshot(const ShearRun&) {}
  virtual void trajectory_frame(const ShearRun&) {}
  virtual void checkpoint(const ShearRun&) {}
  /// Return false to end the run early (state stays running; resumable).
  virtual bool keep_going(const ShearRun&) { return true; }
  /// Asked every integrity_check_steps steps and at each sample: true ends the run there, at a
  /// whole step (state stays running; a checkpoint taken then resumes bit for bit).
  virtual bool stop_requested(const ShearRun&) { return false; }
};

/// Take over a prepared sample for this run: its law, time step, skin and thread split, with
/// every contact's tangential spring kept; forces at the current state. No step is taken.
System adopt_sample(const DemScene& scene, System prepared, int threads);

/// Use `threads` threads from now on, keeping the neighbour list and every contact's spring.
void use_threads(System& s, int threads);

/// The steps start_shear relaxes a sample under normal stress N with time step dt before the
/// clock starts: 5 inertial times, at most 20000 steps.
std::uint64_t settling_steps(double normal_stress, double dt);

/// Take over a prepared sample: apply the scene's normal stress, relax, start the clock.
ShearRun start_shear(const DemScene& scene, System prepared, int threads);

/// Measure the slab profile of the current step (forces recorded in `record`) on slabs placed
/// between the walls as they are now, and add it to the run's blocks; returns it.
SlabSample sample_profiles(ShearRun& run, const ContactRecord& record);

/// A grain has left the layer or a state is not finite: the first such grain, named by its
/// id (Grains::id, stable across the spatial sort), as a message; empty when every free grain
/// lies between the wall lines and every position is finite.
std::string layer_integrity_problem(const System& s);

/// One sample of the current state (its contact forces in `record`, entries as in
/// s.list): the series, the slab profiles, a snapshot and trajectory frame when due, the
/// run's state (strain reached, SBC flow stopped, time limit; with run.until_steady the strain
/// target moves on in chunks of run.strain / 2 until the run is steady or at run.max_strain),
/// then observer.sampled.
/// Returns true when a checkpoint is due (the caller accounts time, counts it and calls
/// observer.checkpoint). run_shear calls it at every sample step; states computed elsewhere
/// (another engine's frames) go through the same function, so both are measured alike.
bool take_sample(ShearRun& run, const ContactRecord& record, RunObserver& observer);

/// Steps between checks of every grain for NaN and leaks (layer_integrity_problem), at every
/// multiple of it and at each sample: a blow-up is reported within this many steps of its start.
inline constexpr std::uint64_t integrity_check_steps = 100;

/// Samples between snapshots: run.snapshot_every / run.sample_every under RBC; under SBC the
/// same strain at the start rate (run.initial_inertial_number, else I = 1e-2) in 0.5 t_i
/// samples. Snapshots are thus uniform in time, as the paper's random instants, and an
/// intermittent SBC run is not over-sampled in its fast periods.
std::uint64_t snapshot_samples(const DemScene& scene);

/// Step until the run ends (or an observer asks to stop). Throws BlowUp.
void run_shear(ShearRun& run, RunObserver& observer);

}  // namespace gouge::dem

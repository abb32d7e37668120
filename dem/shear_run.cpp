#include "dem/shear_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "common/units.hpp"
#include "dem/integrator.hpp"
#include "dem/preparation.hpp"
#include "dem/run_summary.hpp"

namespace gouge::dem {

const char* to_string(RunState state) {
  switch (state) {
    case RunState::running:
      return "running";
    case RunState::steady:
      return "steady";
    case RunState::stopped:
      return "stopped";
    case RunState::transient:
      return "transient";
    case RunState::failed:
      return "failed";
  }
  return "unknown";
}

namespace {

double inertial_time(double normal_stress) { return std::sqrt(units::grain_density / normal_stress); }

void add_to_blocks(ShearRun& run, const SlabSample& slabs, double slab_area) {
  if (run.blocks.empty() || run.blocks.back().samples == run.scene.run.samples_per_block) {
    ProfileBlock b;
    for (auto* v : {&b.solid_fraction, &b.free_area, &b.area_velocity, &b.stress_xy, &b.stress_yy})
      v->assign(run.grid.count, 0.0);
    run.blocks.push_back(std::move(b));
  }
  ProfileBlock& b = run.blocks.back();
  for (std::size_t k = 0; k < run.grid.count; ++k) {
    b.solid_fraction[k] += slabs.solid_area[k] / slab_area;
    b.free_area[k] += slabs.free_area[k];
    b.area_velocity[k] += slabs.area_velocity[k];
    b.stress_xy[k] += slabs.stress_xy[k];
    b.stress_yy[k] += slabs.stress_yy[k];
  }
  ++b.samples;
}

/// Mean inertial number over the last `window` time units, from the top wall's travel.
bool flow_has_stopped(const ShearRun& run) {
  const auto& series = run.series;
  const double t_i = inertial_time(run.system.loading.normal_stress);
  const double window = run.scene.run.stop_window * t_i;
  if (series.empty() || series.back().time < window) return false;
  std::size_t k = series.size() - 1;
  while (k > 0 && series.back().time - series[k].time < window) --k;
  const double dt = series.back().time - series[k].time;
  if (dt <= 0.0) return false;
  const double travel = (series.back().strain - series[k].strain) * run.thickness0;
  const double mean_inertial = std::abs(travel) / dt * t_i / run.thickness0;
  return mean_inertial < run.scene.run.stop_inertial_number;
}

/// With run.until_steady: is the run steady by the verdict at this chunk boundary, or at its
/// cap? Judged once per chunk of run.strain / 2 past run.strain (stateless: from the last two
/// samples' strains, so a resumed run judges at the same samples).
bool target_reached(const ShearRun& run) {
  const RunSpec& spec = run.scene.run;
  if (!spec.until_steady) return true;
  const double strain = run.series.back().strain;
  if (strain >= spec.strain_cap()) return true;
  const double chunk = 0.5 * spec.strain;
  auto chunk_index = [&](double e) { return e < spec.strain ? -1.0 : std::floor((e - spec.strain) / chunk); };
  const double previous = run.series.size() >= 2 ? run.series[run.series.size() - 2].strain : 0.0;
  if (chunk_index(strain) <= chunk_index(previous)) return false;
  SeriesContext context = series_context(run);
  context.state = RunState::steady;
  return summarise_series(run.series, context).state == RunState::steady;
}

}  // namespace

std::uint64_t snapshot_samples(const DemScene& scene) {
  const RunSpec& r = scene.run;
  double samples = r.snapshot_every / r.sample_every;
  if (scene.loading.mode == LoadingMode::stress) {
    const double start_rate = r.initial_inertial_number > 0 ? r.initial_inertial_number : 1e-2;
    samples = r.snapshot_every / (0.5 * start_rate);  // strain per sample: I x 0.5 t_i / t_i
  }
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(std::min(samples, 1e9))));
}

void use_threads(System& s, int threads) {
  s.threads = threads;
  if (s.list.thread_rows.size() != static_cast<std::size_t>(threads) + 1) balance_rows(s.list, threads);
}

System adopt_sample(const DemScene& scene, System prepared, int threads) {
  System s = std::move(prepared);
  s.law = scene.sample.law;
  s.dt = scene_time_step(scene);
  s.list.skin = scene.run.skin;  // the rebuild below carries every listed pair's spring over
  use_threads(s, threads);
  s.loading.mode = LoadingMode::rate;
  s.loading.wall_velocity = 0.0;
  s.loading.normal_stress = scene.loading.normal_stress;
  initialise_forces(s);
  return s;
}

std::string layer_integrity_problem(const System& s) {
  const Grains& g = s.grains;
  // Non-finite positions first: a NaN moves a grain at the next drift but reaches its
  // neighbours' positions a step later, so the first such grain is the likeliest origin.
  std::size_t bad_position = g.free_count, bad_velocity = g.free_count, count = 0;
  for (std::size_t i = 0; i < g.free_count; ++i) {
    const bool position = std::isfinite(g.x[i]) && std::isfinite(g.y[i]);
    const bool velocity = std::isfinite(g.vx[i]) && std::isfinite(g.vy[i]) && std::isfinite(g.omega[i]);
    if (!position && bad_position == g.free_count) bad_position = i;
    if (!velocity && bad_velocity == g.free_count) bad_velocity = i;
    count += !(position && velocity);
  }
  if (count > 0) {
    const std::size_t i = bad_position < g.free_count ? bad_position : bad_velocity;
    return std::string("non-finite ") + (bad_position < g.free_count ? "position" : "velocity") + " of grain id " +
           std::to_string(g.id[i]) + " (" + std::to_string(count) + " grain(s) non-finite)";
  }
  if (!std::isfinite(s.top.y) || !std::isfinite(s.top.vx) || !std::isfinite(s.top.vy))
    return "non-finite top-wall state";
  for (std::size_t i = 0; i < g.free_count; ++i) {
    if (g.y[i] < s.bottom_y || g.y[i] > s.top.y)
      return "grain id " + std::to_string(g.id[i]) + " at y = " + std::to_string(g.y[i] - s.bottom_y) +
             " has left the layer through the " + (g.y[i] < s.bottom_y ? "bottom" : "top") +
             " wall (walls.spacing too wide for the grain sizes?)";
  }
  return {};
}

SlabSample sample_profiles(ShearRun& run, const ContactRecord& record) {
  const SlabGrid grid = slab_grid_between_walls(run.system, run.grid.count);
  SlabSample slabs = measure_slabs(run.system, grid, record);
  add_to_blocks(run, slabs, run.system.box.length * grid.width);
  return slabs;
}

std::uint64_t settling_steps(double normal_stress, double dt) {
  const auto steps = static_cast<std::uint64_t>(std::ceil(5.0 * inertial_time(normal_stress) / dt));
  return std::min<std::uint64_t>(steps, 20000);
}

ShearRun start_shear(const DemScene& scene, System prepared, int threads) {
  ShearRun run;
  run.scene = scene;
  resolve_defaults(run.scene);
  run.system = adopt_sample(scene, std::move(prepared), threads);
  System& s = run.system;
  // Settle under this run's normal stress, wall held in x.
  relax(s, 0.05, settling_steps(scene.loading.normal_stress, s.dt));
  for (auto* v : {&s.grains.vx, &s.grains.vy, &s.grains.omega}) std::fill(v->begin(), v->end(), 0.0);
  s.top.vx = s.top.vy = 0.0;
  run.thickness0 = s.thickness();
  s.loading = resolved_loading(scene.loading, run.thickness0);
  double start_velocity = scene.run.initial_velocity;
  if (scene.run.initial_inertial_number > 0)
    start_velocity =
        units::wall_velocity_for(scene.run.initial_inertial_number, run.thickness0, scene.loading.normal_stress);
  if (start_velocity < 0) start_velocity = s.loading.mode == LoadingMode::rate ? s.loading.wall_velocity : 0.0;
  s.top.vx = start_velocity;
  for (std::size_t i = 0; i < s.grains.free_count; ++i)
    s.grains.vx[i] = start_velocity * std::clamp((s.grains.y[i] - s.bottom_y) / run.thickness0, 0.0, 1.0);
  s.time = 0.0;
  s.step = 0;
  rebase_top_wall(s);
  initialise_forces(s);
  run.grid = make_slab_grid(s.bottom_y, run.thickness0);
  const double sample_time = s.loading.mode == LoadingMode::rate
                                 ? scene.run.sample_every * run.thickness0 / s.loading.wall_velocity
                                 : 0.5 * inertial_time(scene.loading.normal_stress);
  run.sample_interval = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(sample_time / s.dt)));
  run.next_sample_step = run.sample_interval;
  run.next_checkpoint_strain = scene.run.checkpoint_every;
  run.next_trajectory_strain = scene.run.trajectory_every;
  return run;
}

bool take_sample(ShearRun& run, const ContactRecord& record, RunObserver& observer) {
  const System& s = run.system;
  const RunSpec& spec = run.scene.run;
  const double strain = run.strain();
  run.series.push_back(measure_series(s, strain, spec.wall_exclusion));
  const SlabSample slabs = sample_profiles(run, record);
  if (run.series.size() % snapshot_samples(run.scene) == 0) {
    run.snapshots.time.push_back(s.time);
    run.snapshots.velocity_x.push_back(slabs.velocity());
    run.snapshots.porosity.push_back(slabs.porosity(s.box.length * s.thickness() / run.grid.count));
    observer.snapshot(run);
  }
  if (spec.trajectory_every > 0 && strain >= run.next_trajectory_strain) {
    ++run.trajectory_frames;
    observer.trajectory_frame(run);
    run.next_trajectory_strain += spec.trajectory_every;
  }
  if (s.loading.mode == LoadingMode::stress && flow_has_stopped(run)) {
    run.state = RunState::stopped;
    run.stop_time = s.time;
    run.stop_strain = strain;
  } else if (strain >= spec.strain && target_reached(run)) {
    run.state = RunState::steady;
  } else if (spec.max_time > 0 && s.time >= spec.max_time) {
    run.state = RunState::transient;
  }
  observer.sampled(run);
  if (strain < run.next_checkpoint_strain && run.state == RunState::running) return false;
  while (run.next_checkpoint_strain <= strain) run.next_checkpoint_strain += spec.checkpoint_every;
  return true;
}

void run_shear(ShearRun& run, RunObserver& observer) {
  resolve_defaults(run.scene);
  System& s = run.system;
  const RunSpec& spec = run.scene.run;
  ContactRecord record;
  std::clock_t cpu_mark = std::clock();
  auto wall_mark = std::chrono::steady_clock::now();
  auto account_time = [&] {
    const std::clock_t c = std::clock();
    const auto w = std::chrono::steady_clock::now();
    run.cpu_seconds += static_cast<double>(c - cpu_mark) / CLOCKS_PER_SEC;
    run.wall_seconds += std::chrono::duration<double>(w - wall_mark).count();
    cpu_mark = c;
    wall_mark = w;
  };
  auto check_overlap = [&] {
    if (s.last_contacts.max_overlap > spec.max_overlap)
      throw BlowUp("overlap " + std::to_string(s.last_contacts.max_overlap) +
                       " of the contact distance exceeds run.max_overlap = " + std::to_string(spec.max_overlap),
                   s.step);
  };
  auto check_integrity = [&] {
    if (const std::string problem = layer_integrity_problem(s); !problem.empty()) throw BlowUp(problem, s.step);
  };
  while (run.state == RunState::running) {
    // The steps between samples in one go (one OpenMP team with several threads), then the
    // sample step with the contact forces recorded.
    // Checked at every multiple of integrity_check_steps (a NaN or leak is named within that
    // many steps).
    while (run.next_sample_step > s.step + 1) {
      const std::uint64_t to_check = integrity_check_steps - s.step % integrity_check_steps;
      advance(s, std::min(run.next_sample_step - s.step - 1, to_check));
      check_overlap();
      check_integrity();
      if (observer.stop_requested(run)) {
        account_time();
        return;
      }
    }
    step(s, &record);
    check_overlap();
    check_integrity();
    run.next_sample_step += run.sample_interval;
    if (take_sample(run, record, observer)) {
      account_time();
      ++run.checkpoints;
      observer.checkpoint(run);
    }
    if (run.state == RunState::running && (!observer.keep_going(run) || observer.stop_requested(run))) break;
  }
  account_time();
}

}  // namespace gouge::dem

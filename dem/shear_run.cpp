#include "dem/shear_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "common/units.hpp"
#include "dem/integrator.hpp"
#include "dem/preparation.hpp"
#include "dem/steady_state.hpp"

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

}  // namespace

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
  if (!std::isfinite(s.top.y) || !std::isfinite(s.top.vx) || !std::isfinite(s.top.vy))
    return "non-finite top-wall state";
  for (std::size_t i = 0; i < g.free_count; ++i) {
    if (!std::isfinite(g.x[i]) || !std::isfinite(g.y[i]) || !std::isfinite(g.vx[i]) || !std::isfinite(g.vy[i]) ||
        !std::isfinite(g.omega[i]))
      return "non-finite state of grain " + std::to_string(i);
    if (g.y[i] < s.bottom_y || g.y[i] > s.top.y)
      return "grain " + std::to_string(i) + " at y = " + std::to_string(g.y[i] - s.bottom_y) +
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

ShearRun start_shear(const DemScene& scene, System prepared, int threads) {
  ShearRun run;
  run.scene = scene;
  resolve_defaults(run.scene);
  run.system = adopt_sample(scene, std::move(prepared), threads);
  System& s = run.system;
  // Settle under this run's normal stress, wall held in x.
  const auto settle_steps =
      static_cast<std::uint64_t>(std::ceil(5.0 * inertial_time(scene.loading.normal_stress) / s.dt));
  relax(s, 0.05, std::min<std::uint64_t>(settle_steps, 20000));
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
  run.next_snapshot_strain = scene.run.snapshot_every;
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
  if (strain >= run.next_snapshot_strain) {
    run.snapshots.time.push_back(s.time);
    run.snapshots.velocity_x.push_back(slabs.velocity());
    run.snapshots.porosity.push_back(slabs.porosity(s.box.length * s.thickness() / run.grid.count));
    run.next_snapshot_strain += spec.snapshot_every;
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
  } else if (strain >= spec.strain) {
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
  while (run.state == RunState::running) {
    // The steps between samples in one go (one OpenMP team with several threads), then the
    // sample step with the contact forces recorded.
    if (run.next_sample_step > s.step + 1) {
      advance(s, run.next_sample_step - s.step - 1);
      check_overlap();
    }
    step(s, &record);
    check_overlap();
    if (const std::string problem = layer_integrity_problem(s); !problem.empty()) throw BlowUp(problem, s.step);
    run.next_sample_step += run.sample_interval;
    if (take_sample(run, record, observer)) {
      account_time();
      ++run.checkpoints;
      observer.checkpoint(run);
    }
    if (run.state == RunState::running && !observer.keep_going(run)) break;
  }
  account_time();
}

namespace {

double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double denom = n * sxx - sx * sx;
  return denom != 0.0 ? (n * sxy - sx * sy) / denom : 0.0;
}

}  // namespace

RunSummary summarise(const ShearRun& run) {
  RunSummary out;
  out.state = run.state;
  const std::size_t spb = run.scene.run.samples_per_block;
  // Complete blocks only.
  std::size_t blocks = run.blocks.size();
  if (blocks && run.blocks.back().samples < spb) --blocks;
  const auto& series = run.series;
  std::vector<double> friction_blocks(blocks), porosity_blocks(blocks), com_blocks(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    double f = 0, p = 0, v = 0;
    for (std::size_t k = b * spb; k < (b + 1) * spb; ++k) {
      f += series[k].friction_boundary;
      p += series[k].porosity;
      v += series[k].com_velocity_x;
    }
    friction_blocks[b] = f / spb;
    porosity_blocks[b] = p / spb;
    com_blocks[b] = v / spb;
  }
  out.first_block =
      std::max({mser_truncation(friction_blocks), mser_truncation(porosity_blocks), mser_truncation(com_blocks)});
  if (run.state == RunState::steady && (blocks < 4 || out.first_block + 1 >= blocks / 2))
    out.state = RunState::transient;
  const std::size_t first = std::min(out.first_block * spb, series.empty() ? 0 : series.size() - 1);
  out.transient_strain = series.empty() ? 0.0 : series[first].strain;

  auto column = [&](auto member) {
    std::vector<double> v(series.size());
    for (std::size_t k = 0; k < series.size(); ++k) v[k] = member(series[k]);
    return v;
  };
  const double normal_stress = run.system.loading.normal_stress;
  out.normal_stress = normal_stress;
  const auto velocity = batch_mean(column([](const SeriesSample& q) { return q.top_velocity_x; }), first);
  const auto thickness = batch_mean(column([](const SeriesSample& q) { return q.thickness; }), first);
  out.wall_velocity = velocity.mean;
  out.thickness = thickness.mean;
  out.inertial_number = units::inertial_number(velocity.mean, thickness.mean, normal_stress);
  // SBC: the answer is I; its error comes from the wall velocity's batch means (RBC: ~0).
  out.inertial_number_err = units::inertial_number(velocity.error, thickness.mean, normal_stress);
  out.nominal_shear_rate = velocity.mean / thickness.mean;
  const auto fb = batch_mean(column([](const SeriesSample& q) { return q.friction_boundary; }), first);
  out.friction_boundary = fb.mean;
  out.friction_boundary_err = fb.error;
  if (run.system.loading.mode == LoadingMode::stress) {
    out.friction = run.system.loading.shear_stress / normal_stress;
    out.friction_err = 0.0;
  } else {
    out.friction = fb.mean;
    out.friction_err = fb.error;
  }
  const auto por = batch_mean(column([](const SeriesSample& q) { return q.porosity; }), first);
  out.porosity = por.mean;
  out.porosity_err = por.error;
  out.shear_stress_fluctuation =
      standard_deviation(column([](const SeriesSample& q) { return q.shear_stress_boundary; }), first) / normal_stress;
  const double v_ref = velocity.mean != 0.0 ? velocity.mean : 1.0;
  const auto sb = batch_mean(column([](const SeriesSample& q) { return q.first_layer_bottom_vx; }), first);
  const auto st =
      batch_mean(column([&](const SeriesSample& q) { return q.top_velocity_x - q.first_layer_top_vx; }), first);
  out.slip_bottom = sb.mean / v_ref;
  out.slip_bottom_err = sb.error / std::abs(v_ref);
  out.slip_top = st.mean / v_ref;
  out.slip_top_err = st.error / std::abs(v_ref);
  out.stop_time = run.stop_time;
  out.stop_strain = run.stop_strain;

  // Profiles from the kept blocks.
  // Slabs sit at fixed fractions of H(t): their heights are those fractions of the mean H.
  const std::size_t n = run.grid.count;
  const double H = out.thickness > 0 ? out.thickness : run.thickness0;
  out.y.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.y[k] = (static_cast<double>(k) + 0.5) * H / static_cast<double>(n);
  const std::size_t b0 = std::min(out.first_block, blocks);
  std::vector<std::vector<double>> vel_blocks(n), por_blocks(n);
  std::vector<double> mu_blocks, bulk_blocks;
  std::vector<double> central_y;
  for (std::size_t k = 0; k < n; ++k)
    if (std::abs(out.y[k] - 0.5 * H) <= 0.25 * H) central_y.push_back(out.y[k]);
  std::vector<double> sum_solid(n, 0), sum_free(n, 0), sum_av(n, 0), sum_sxy(n, 0), sum_syy(n, 0);
  std::size_t samples = 0;
  for (std::size_t b = b0; b < blocks; ++b) {
    const ProfileBlock& blk = run.blocks[b];
    samples += blk.samples;
    double sxy = 0, syy = 0;
    std::vector<double> central_v;
    for (std::size_t k = 0; k < n; ++k) {
      sum_solid[k] += blk.solid_fraction[k];
      sum_free[k] += blk.free_area[k];
      sum_av[k] += blk.area_velocity[k];
      sum_sxy[k] += blk.stress_xy[k];
      sum_syy[k] += blk.stress_yy[k];
      const double v = blk.free_area[k] > 0 ? blk.area_velocity[k] / blk.free_area[k] : 0.0;
      vel_blocks[k].push_back(v);
      por_blocks[k].push_back(1.0 - blk.solid_fraction[k] / static_cast<double>(blk.samples));
      if (out.y[k] >= run.scene.run.wall_exclusion && out.y[k] <= H - run.scene.run.wall_exclusion) {
        sxy += blk.stress_xy[k];
        syy += blk.stress_yy[k];
      }
      if (std::abs(out.y[k] - 0.5 * H) <= 0.25 * H) central_v.push_back(v);
    }
    mu_blocks.push_back(syy != 0 ? sxy / syy : 0.0);
    bulk_blocks.push_back(central_y.size() >= 2 ? slope(central_y, central_v) : 0.0);
  }
  out.velocity_x.assign(n, 0);
  out.velocity_x_err.assign(n, 0);
  out.porosity_profile.assign(n, 0);
  out.porosity_profile_err.assign(n, 0);
  out.stress_xy.assign(n, 0);
  out.stress_yy.assign(n, 0);
  out.shear_rate.assign(n, 0);
  if (samples > 0) {
    for (std::size_t k = 0; k < n; ++k) {
      out.velocity_x[k] = sum_free[k] > 0 ? sum_av[k] / sum_free[k] : 0.0;
      out.velocity_x_err[k] = batch_mean(vel_blocks[k], 0).error;
      out.porosity_profile[k] = 1.0 - sum_solid[k] / static_cast<double>(samples);
      out.porosity_profile_err[k] = batch_mean(por_blocks[k], 0).error;
      out.stress_xy[k] = sum_sxy[k] / samples;
      out.stress_yy[k] = sum_syy[k] / samples;
    }
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == n ? k : k + 1;
      if (hi > lo) out.shear_rate[k] = (out.velocity_x[hi] - out.velocity_x[lo]) / (out.y[hi] - out.y[lo]);
    }
    const auto mu = batch_mean(mu_blocks, 0);
    out.friction_stress = mu.mean;
    out.friction_stress_err = mu.error;
    const auto bulk = batch_mean(bulk_blocks, 0);
    out.bulk_shear_rate = bulk.mean;
    out.bulk_shear_rate_err = bulk.error;
  }
  return out;
}

}  // namespace gouge::dem

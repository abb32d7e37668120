#include "dem/preparation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <string>

#include "common/units.hpp"
#include "dem/integrator.hpp"
#include "dem/measurements.hpp"
#include "dem/walls.hpp"

namespace gouge::dem {

namespace {

void set_grain(Grains& g, std::size_t i, double x, double y, double diameter) {
  g.x[i] = x;
  g.y[i] = y;
  g.radius[i] = 0.5 * diameter;
  g.mass[i] = units::disk_mass(diameter);
}

void zero_motion(System& s) {
  Grains& g = s.grains;
  std::fill(g.vx.begin(), g.vx.end(), 0.0);
  std::fill(g.vy.begin(), g.vy.end(), 0.0);
  std::fill(g.omega.begin(), g.omega.end(), 0.0);
  s.top.vx = s.top.vy = 0.0;
}

/// Throws StopRequested when `stop` says so; `during` names the stage.
void stop_if_asked(const StopCheck& stop, const char* during) {
  if (stop && stop()) throw StopRequested(std::string("stopped during ") + during);
}

/// advance() in pieces of at most 1000 steps, asking `stop` between them (the same steps: a
/// run split into pieces steps exactly as in one call).
void advance_checked(System& s, std::uint64_t steps, const StopCheck& stop, const char* during) {
  for (std::uint64_t done = 0; done < steps;) {
    const std::uint64_t piece = std::min<std::uint64_t>(1000, steps - done);
    advance(s, piece);
    done += piece;
    stop_if_asked(stop, during);
  }
}

/// 6. The slow pre-shear: from the pre-shear's I down to preshear_slow_inertial_number,
///    geometrically over the first 60% of preshear_slow_strain (the wall velocity set anew
///    every 0.005 strain), then at that I for the rest. The porosity follows Eq. 8 down to its
///    quasistatic value; a strain of ~0.1 per decade of I suffices for it to relax.
void slow_preshear(System& s, const SampleSpec& spec, double thickness, const StopCheck& stop) {
  if (spec.preshear_slow_inertial_number <= 0 || spec.preshear_slow_strain <= 0) return;
  const double total = spec.preshear_slow_strain, falling = 0.6 * total, piece = 0.005;
  const double ratio = spec.preshear_slow_inertial_number / spec.preshear_inertial_number;
  for (double done = 0.0; done < total; done += piece) {
    const double progress = std::min(1.0, (done + 0.5 * piece) / falling);
    const double I = spec.preshear_inertial_number * std::pow(ratio, progress);
    s.loading.wall_velocity = units::wall_velocity_for(I, thickness, spec.preparation_stress);
    const auto steps = static_cast<std::uint64_t>(std::ceil(piece * thickness / (s.loading.wall_velocity * s.dt)));
    advance_checked(s, steps, stop, "the slow pre-shear");
  }
}

}  // namespace

std::uint64_t settle(System& s, double normal_stress, double damping, std::uint64_t max_steps, const StopCheck& stop) {
  s.loading.normal_stress = normal_stress;
  const double saved = s.background_damping;
  s.background_damping = damping;
  // Still: wall speed below 1e-4 of the inertial velocity sqrt(N/rho) and kinetic energy per
  // grain below 1e-8 N (both checked every 500 steps).
  const double still_speed = 1e-4 * std::sqrt(normal_stress / units::grain_density);
  const double still_energy = 1e-8 * normal_stress * static_cast<double>(s.grains.free_count);
  std::uint64_t k = 0;  // steps taken; on a still check, the index of the step checked
  while (k < max_steps) {
    const std::uint64_t chunk = std::min<std::uint64_t>(500 - k % 500, max_steps - k);
    advance(s, chunk);
    k += chunk;
    if (stop && stop()) {
      s.background_damping = saved;
      throw StopRequested("stopped while settling");
    }
    if (k % 500 == 0 && std::abs(s.top.vy) < still_speed && kinetic_energy(s) < still_energy) {
      --k;
      break;
    }
  }
  s.background_damping = saved;
  return k;
}

void relax(System& s, double damping, std::uint64_t steps) {
  const double saved = s.background_damping;
  s.background_damping = damping;
  advance(s, steps);
  s.background_damping = saved;
}

double prepared_porosity(const System& s) { return global_porosity(s, std::min(6.0, 0.25 * s.thickness())); }

namespace {

/// 1. Grains on a jittered lattice between two wall lines, frictionless, at rest.
System initial_lattice(const SampleSpec& spec, const PreparationOptions& options) {
  std::mt19937_64 rng(spec.seed);
  const double length = spec.layer.length;
  const WallLine bottom = make_wall_line(spec.walls, spec.sizes, length, rng);
  const WallLine top = make_wall_line(spec.walls, spec.sizes, length, rng);

  // Count grains so that they fill H at the target packing (the walls' half-grains excluded).
  const double mean_sq = mean_square_diameter(spec.sizes);
  const double free_height = spec.layer.thickness - 1.0;
  const auto n_free = static_cast<std::size_t>(
      std::lround(options.packing_fraction * length * free_height / (0.25 * units::pi * mean_sq)));
  std::vector<double> diameters = draw_diameters(spec.sizes, n_free, rng);

  System s;
  s.box.length = length;
  s.law = spec.law;
  s.threads = options.threads;
  s.list.skin = 0.3;
  Grains& g = s.grains;
  g.free_count = n_free;
  g.bottom_count = bottom.x.size();
  g.top_count = top.x.size();
  g.resize(n_free + g.bottom_count + g.top_count);

  const double pitch = spec.sizes.largest() + 0.02;
  const auto columns = static_cast<std::size_t>(std::max(1.0, std::floor(length / pitch)));
  const double pitch_x = length / static_cast<double>(columns);
  // Rows shifted by random fractions of the pitch: a square lattice's straight columns of
  // frictionless grains carry the compacting wall's force like struts and jam a tall layer
  // at porosity ~0.47.
  std::uniform_real_distribution<double> jitter(-0.01, 0.01), row_shift(0.0, 1.0);
  double shift = 0.0;
  for (std::size_t i = 0; i < n_free; ++i) {
    const std::size_t row = i / columns, column = i % columns;
    if (column == 0) shift = row_shift(rng) * pitch_x;
    set_grain(g, i, s.box.wrap((static_cast<double>(column) + 0.5) * pitch_x + shift + jitter(rng)),
              (static_cast<double>(row) + 1.0) * pitch + jitter(rng), diameters[i]);
  }
  const double rows = std::ceil(static_cast<double>(n_free) / static_cast<double>(columns));
  s.bottom_y = 0.0;
  s.top.y = (rows + 1.0) * pitch;
  for (std::size_t k = 0; k < g.bottom_count; ++k)
    set_grain(g, g.bottom_begin() + k, bottom.x[k], 0.0, bottom.diameter[k]);
  s.top.offset_x = top.x;
  s.top.mass = 0.0;
  for (std::size_t k = 0; k < g.top_count; ++k) {
    set_grain(g, g.top_begin() + k, top.x[k], s.top.y, top.diameter[k]);
    s.top.mass += g.mass[g.top_begin() + k];
  }
  for (std::size_t i = 0; i < g.size(); ++i) {
    const bool wall = g.is_wall(i);
    g.inv_mass[i] = wall ? 0.0 : 1.0 / g.mass[i];
    g.inv_inertia[i] = wall ? 0.0 : 2.0 / (g.mass[i] * g.radius[i] * g.radius[i]);
    g.inv_contact_mass[i] = i < g.bottom_begin() ? 1.0 / g.mass[i] : (i < g.top_begin() ? 0.0 : 1.0 / s.top.mass);
  }

  s.loading.mode = LoadingMode::rate;
  s.loading.wall_velocity = 0.0;
  s.loading.normal_stress = spec.preparation_stress;
  s.dt = default_time_step(spec.law, units::disk_mass(spec.sizes.smallest()));
  s.law.mu_g = 0.0;
  initialise_forces(s);
  return s;
}

void compact(System& s, const SampleSpec& spec, const PreparationOptions& options) {
  const double length = spec.layer.length;
  // 2. Compaction at constant wall speed until the packing jams: the wall force, averaged
  //    over windows of 250 steps, carries ten times the preparation stress in `jam_windows`
  //    windows in a row. The first impact of the wall on the loose lattice's top row also
  //    exceeds that force for a few contact times; a single window let it end the compaction
  //    of tall layers at the start (H = 192 began shear at porosity 0.27).
  const double jam_force = 10.0 * spec.preparation_stress * length;
  constexpr int jam_windows = 4;
  // A disordered packing of frictionless disks jams near porosity 0.16; a force carried at a
  // porosity above jam_porosity comes from the dense front ahead of the wall while the rest of
  // the layer is still loose (a tall layer's compaction would then be left to the drag-slowed
  // settling below, which needs ~gamma m H^2 / (N d^2) time units: far too long at H = 192),
  // unless the force is a hundred times the jamming force (the packing carries it, whatever
  // its porosity; the final check decides).
  constexpr double jam_porosity = 0.20;
  s.background_damping = 0.01;
  const auto max_steps = static_cast<std::uint64_t>(4.0 * s.top.y / (options.compaction_speed * s.dt));
  double window_force = 0.0;
  int jammed_windows = 0;
  for (std::uint64_t k = 0; k < max_steps; ++k) {
    s.top.vy = -options.compaction_speed;
    step(s);
    s.top.vy = -options.compaction_speed;
    window_force += s.top.contact_fy;
    if (k % 250 == 249) {
      const double force = window_force / 250.0;
      const bool dense = prepared_porosity(s) < jam_porosity;
      jammed_windows = force > jam_force && (dense || force > 100.0 * jam_force) ? jammed_windows + 1 : 0;
      if (jammed_windows == jam_windows) break;
      window_force = 0.0;
      if (k % 1000 == 999) stop_if_asked(options.stop_requested, "the compaction");
    }
  }
}

void preshear(System& s, const SampleSpec& spec, const StopCheck& stop) {
  // 5. Pre-shear into the critical state (RBC at I = preshear_inertial_number) over
  //    preshear_strain, then hold the wall and settle: this brings the random close packing
  //    of step 3 to the porosity of quasistatic shear, as the paper's slow pre-shear does.
  if (spec.preshear_strain <= 0) return;
  const double thickness = s.thickness();
  s.loading.normal_stress = spec.preparation_stress;
  s.loading.wall_velocity = units::wall_velocity_for(spec.preshear_inertial_number, thickness, spec.preparation_stress);
  // Start from the linear velocity profile, or the shear stays near the top wall for many
  // strains while momentum diffuses down.
  for (std::size_t i = 0; i < s.grains.free_count; ++i)
    s.grains.vx[i] = s.loading.wall_velocity * std::clamp((s.grains.y[i] - s.bottom_y) / thickness, 0.0, 1.0);
  s.top.vx = s.loading.wall_velocity;
  const auto steps = static_cast<std::uint64_t>(spec.preshear_strain * thickness / (s.loading.wall_velocity * s.dt));
  advance_checked(s, steps, stop, "the pre-shear");
  slow_preshear(s, spec, thickness, stop);
  s.loading.wall_velocity = 0.0;
  s.top.vx = 0.0;
  settle(s, spec.preparation_stress, 0.05, 200000, stop);
}

}  // namespace

System prepare_sample(const SampleSpec& spec, const PreparationOptions& options) {
  System s = initial_lattice(spec, options);
  compact(s, spec, options);
  s.background_damping = 0.0;  // settle() applies its own drag; the pre-shear must have none
  // 3. Frictionless relaxation under ten times the preparation stress (a shorter inertial
  //    time), until the wall and the grains are still.
  settle(s, 10.0 * spec.preparation_stress, 0.05, 400000, options.stop_requested);
  // 4. Friction back on, settle under the preparation stress.
  s.law.mu_g = spec.law.mu_g;
  settle(s, spec.preparation_stress, 0.05, 100000, options.stop_requested);
  preshear(s, spec, options.stop_requested);
  s.background_damping = 0.0;
  zero_motion(s);
  rebase_top_wall(s);
  s.time = 0.0;
  s.step = 0;
  initialise_forces(s);
  const double phi = prepared_porosity(s);
  const double L = spec.layer.length, H = spec.layer.thickness;
  if (!options.accepts(L, H, phi)) {
    char why[320];
    std::snprintf(why, sizeof why,
                  "sample preparation (L = %g, H = %g, seed %llu) ended at porosity %.4f, outside the dense-state "
                  "band [%.4f, %.4f] (phi_qs = %.4f); the sample is not used",
                  L, H, static_cast<unsigned long long>(spec.seed), phi, options.lowest(L, H), options.highest(L, H),
                  options.dense_porosity);
    throw PreparationFailed(why);
  }
  return s;
}

}  // namespace gouge::dem

#include "dem/integrator.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "dem/grain_motion.hpp"
#include "dem/spatial_sort.hpp"

namespace gouge::dem {

namespace {

// Per-grain loops run on the contact loop's threads for large systems; below ~4000 grains
// the fork-join cost exceeds the work.
constexpr std::size_t parallel_grains = 4000;

void top_wall_half_kick(System& s) {
  const double h = 0.5 * s.dt;
  TopWall& top = s.top;
  if (s.grains.top_count == 0) return;
  const double fy = top.contact_fy - s.loading.normal_stress * s.box.length;
  top.vy += h * fy / top.mass;
  if (s.loading.mode == LoadingMode::stress) {
    top.vx += h * (top.contact_fx + s.loading.shear_stress * s.box.length) / top.mass;
  } else {
    top.vx = s.loading.wall_velocity;
  }
}

void half_kick(System& s) {
  Grains& g = s.grains;
  const double h = 0.5 * s.dt;
  const long n = static_cast<long>(g.free_count);
#pragma omp parallel num_threads(s.threads) if (s.threads > 1 && g.free_count > parallel_grains)
  {
    const auto parts = static_cast<long>(omp_get_num_threads()), me = static_cast<long>(omp_get_thread_num());
    half_kick_range(g, static_cast<std::size_t>(n * me / parts), static_cast<std::size_t>(n * (me + 1) / parts), h);
  }
  top_wall_half_kick(s);
}

void drift(System& s) {
  Grains& g = s.grains;
  const long n = static_cast<long>(g.free_count);
#pragma omp parallel num_threads(s.threads) if (s.threads > 1 && g.free_count > parallel_grains)
  {
    const auto parts = static_cast<long>(omp_get_num_threads()), me = static_cast<long>(omp_get_thread_num());
    drift_range(g, s.box, static_cast<std::size_t>(n * me / parts), static_cast<std::size_t>(n * (me + 1) / parts),
                s.dt);
  }
  s.top.displacement_x += s.dt * s.top.vx;
  s.top.y += s.dt * s.top.vy;
  sync_wall_grains(s);
}

void sum_wall_forces(System& s) {
  Grains& g = s.grains;
  double fx = 0.0, fy = 0.0;
  for (std::size_t i = g.top_begin(); i < g.size(); ++i) {
    fx += g.fx[i];
    fy += g.fy[i];
  }
  s.top.contact_fx = fx;
  s.top.contact_fy = fy;
}

/// The preparation's viscous drag on free grains [lo, hi), from their half-step velocities.
void apply_background_damping(System& s, std::size_t lo, std::size_t hi) {
  damp_range(s.grains, lo, hi, s.background_damping);
}

void apply_walls(System& s) {
  sum_wall_forces(s);
  if (s.background_damping > 0.0) apply_background_damping(s, 0, s.grains.free_count);
}

void compute_forces(System& s, ContactRecord* record) {
  if (needs_rebuild(s.list, s.grains, s.box)) rebuild_neighbours(s, s.threads);
  s.last_contacts = compute_contact_forces(s.law, s.dt, s.box, s.grains, s.list, s.workspace, s.threads, record);
  apply_walls(s);
}

/// The rest of a step's drift once the free grains have moved (their largest squared move
/// since the last build: `moved_free_sq`): the top wall's first half kick and drift, the wall
/// grains placed, their forces zeroed and their records packed. True when some grain has moved
/// more than half the skin, so the list must be rebuilt before the step's forces.
bool finish_drift(System& s, double moved_free_sq, double* records) {
  Grains& g = s.grains;
  const std::size_t n = g.size();
  top_wall_half_kick(s);
  s.top.displacement_x += s.dt * s.top.vx;
  s.top.y += s.dt * s.top.vy;
  sync_wall_grains(s);
  for (auto* v : {&g.fx, &g.fy, &g.torque}) std::fill(v->begin() + g.free_count, v->end(), 0.0);
  if (records)
    pack_grain_records(g.x.data(), g.y.data(), g.radius.data(), g.inv_contact_mass.data(), g.vx.data(), g.vy.data(),
                       g.omega.data(), g.free_count, n, records);
  const double walls = largest_move_sq(s.list, g, s.box, g.free_count, n);
  return std::max(walls, moved_free_sq) > 0.25 * s.list.skin * s.list.skin;
}

/// The step's end once its forces are final: the force on the top wall and its second half kick.
void finish_step(System& s) {
  sum_wall_forces(s);
  top_wall_half_kick(s);
  s.time += s.dt;
  ++s.step;
}

/// advance on one thread: each step's forces (with the preparation's drag) and the next step's
/// kicks and drift in one sweep (contact_forces_then_move), except on the last step.
void advance_one_thread(System& s, std::uint64_t steps) {
  Grains& g = s.grains;
  const bool packed = s.workspace.kernel == ContactKernel::avx512;
  double* records = packed ? s.workspace.records() : nullptr;
  MotionPass pass;
  pass.h = 0.5 * s.dt;
  pass.dt = s.dt;
  pass.zero_forces = true;
  pass.vector = packed;
  pass.records = records;
  double moved = 0.0, max_overlap = 0.0;
  std::size_t contacts = 0;
  bool moved_already = false;  // this step's free-grain move was fused into the last step's forces
  for (std::uint64_t k = 0; k < steps; ++k) {
    pass.x_ref = s.list.x_ref.data();
    pass.y_ref = s.list.y_ref.data();
    if (!moved_already) {
      pass.finish_previous = k > 0;
      moved = move_grains(g, s.box, 0, g.free_count, pass);
    }
    bool records_packed = packed;
    if (finish_drift(s, moved, records)) {
      rebuild_neighbours(s, 1);  // the builder also writes the flat rows
      records_packed = false;    // a spatial sort relabels the grains
      pass.x_ref = s.list.x_ref.data();
      pass.y_ref = s.list.y_ref.data();
    }
    ContactSummary c;
    moved_already = k + 1 < steps;
    if (moved_already) {
      pass.finish_previous = true;
      c = contact_forces_then_move(s.law, s.dt, s.box, g, s.list, s.workspace, records_packed, s.background_damping,
                                   pass, moved);
    } else {
      TeamReady ready;
      ready.records_packed = records_packed;
      ready.forces_zeroed = true;
      c = team_contact_forces(s.law, s.dt, s.box, g, s.list, s.workspace, 0, nullptr, ready);
      if (s.background_damping > 0.0) apply_background_damping(s, 0, g.free_count);
    }
    max_overlap = std::max(max_overlap, c.max_overlap);
    contacts = c.contacts;
    finish_step(s);
  }
  half_kick_range(g, 0, g.free_count, pass.h);  // the last step's second half kick
  s.last_contacts = {max_overlap, contacts};
}

}  // namespace

void sync_wall_grains(System& s) {
  Grains& g = s.grains;
  for (std::size_t i = g.bottom_begin(); i < g.top_begin(); ++i) {
    g.y[i] = s.bottom_y;
    g.vx[i] = g.vy[i] = g.omega[i] = 0.0;
  }
  for (std::size_t k = 0, i = g.top_begin(); i < g.size(); ++i, ++k) {
    g.x[i] = s.box.wrap(s.top.offset_x[k] + s.top.displacement_x);
    g.y[i] = s.top.y;
    g.vx[i] = s.top.vx;
    g.vy[i] = s.top.vy;
    g.omega[i] = 0.0;
  }
}

void rebase_top_wall(System& s) {
  for (auto& x : s.top.offset_x) x = s.box.wrap(x + s.top.displacement_x);
  s.top.displacement_x = 0.0;
}

void initialise_forces(System& s) {
  sync_wall_grains(s);
  build_neighbour_list(s.list, s.grains, s.box, s.threads);
  const double dt = s.dt;
  s.dt = 0.0;  // forces at the current state without advancing the springs
  compute_forces(s, nullptr);
  s.dt = dt;
}

void advance(System& s, std::uint64_t steps) {
  if (steps == 0) return;
  const int team = std::max(1, s.threads);
  if (needs_rebuild(s.list, s.grains, s.box) || s.list.thread_rows.size() != static_cast<std::size_t>(team) + 1)
    build_neighbour_list(s.list, s.grains, s.box, team);
  Grains& g = s.grains;
  std::vector<double> moved(static_cast<std::size_t>(team), 0.0);
  std::vector<ContactSummary> summaries(static_cast<std::size_t>(team));
  std::vector<double> overlaps(static_cast<std::size_t>(team), 0.0);
  prepare_workspace(s.workspace, team);
  prepare_records(s.workspace, g.size());
  ensure_flat_rows(s.list);
  if (team == 1) return advance_one_thread(s, steps);
  const bool packed = s.workspace.kernel == ContactKernel::avx512;
  // Three barriers a step. Each member moves its share of the free grains, which is inside its
  // share of the force reduction (free grains come first and are split the same way), so its
  // half kicks read only forces it summed itself; the member whose share holds the top wall's
  // grains (the last) finishes the wall's step alone. A grain's second half kick is taken in
  // the same pass as the next step's first and its drift (move_grains: the same operations, in
  // the same order). When a step needs a new neighbour list the team stops after its drift, the
  // list is rebuilt by a team of its own (build_neighbour_list), and the team starts again at
  // that step's forces.
  const std::size_t n = g.size();
  const bool wall_in_last_share = g.top_begin() >= share_begin(n, team, team - 1);
  std::uint64_t done = 0;
  bool resume_at_forces = false;
  while (done < steps) {
    std::uint64_t stopped_at = steps;  // the step whose list is to be rebuilt, or steps
#pragma omp parallel num_threads(team)
    {
      const int me = omp_get_thread_num();
      const auto mine = static_cast<std::size_t>(me);
      const std::size_t free_lo = std::min(g.free_count, share_begin(n, team, me)),
                        free_hi = std::min(g.free_count, share_begin(n, team, me + 1));
      const double h = 0.5 * s.dt;
      double* records = packed ? s.workspace.records() : nullptr;
      for (std::uint64_t k = done; k < steps; ++k) {
        if (!(resume_at_forces && k == done)) {
          MotionPass pass;
          pass.h = h;
          pass.dt = s.dt;
          pass.finish_previous = k > done;
          pass.zero_forces = true;
          pass.vector = packed;
          pass.records = records;
          pass.x_ref = s.list.x_ref.data();
          pass.y_ref = s.list.y_ref.data();
          moved[mine] = move_grains(g, s.box, free_lo, free_hi, pass);
#pragma omp barrier
#pragma omp single
          if (finish_drift(s, *std::max_element(moved.begin(), moved.end()), records)) stopped_at = k;
          if (stopped_at == k) break;  // every member reads it after the single's barrier
        }
        TeamReady ready;
        ready.records_packed = packed && !(resume_at_forces && k == done);
        ready.forces_zeroed = true;  // by the pass and the single above
        const ContactSummary c = team_contact_forces(s.law, s.dt, s.box, g, s.list, s.workspace, me, nullptr, ready);
        overlaps[mine] = std::max(overlaps[mine], c.max_overlap);
        summaries[mine].contacts = c.contacts;
        // The member's share of the forces is final here: the drag (preparation) on its grains.
        if (s.background_damping > 0.0) apply_background_damping(s, free_lo, free_hi);
        if (!wall_in_last_share) {
#pragma omp barrier
        }
        if (me == team - 1) finish_step(s);
        if (k + 1 == steps) half_kick_range(g, free_lo, free_hi, h);  // the last step's second half kick
      }
    }
    if (stopped_at == steps) break;
    // The step stopped after its drift: its second half kick and the previous one's are done.
    rebuild_neighbours(s, team);
    done = stopped_at;
    resume_at_forces = true;
  }
  double max_overlap = 0.0;
  std::size_t contacts = 0;
  for (std::size_t m = 0; m < summaries.size(); ++m)
    contacts += summaries[m].contacts, max_overlap = std::max(max_overlap, overlaps[m]);
  s.last_contacts = {max_overlap, contacts};
}

void step(System& s, ContactRecord* record) {
  half_kick(s);
  drift(s);
  compute_forces(s, record);
  half_kick(s);
  s.time += s.dt;
  ++s.step;
}

ThreadChoice fastest_thread_count(const System& s, int max_threads, std::uint64_t trial_steps) {
  ThreadChoice choice;
  const int top = std::max(1, std::min(max_threads, omp_get_num_procs()));
  // ~2e6 particle-steps per trial and count (0.05-0.1 s here, ~1% of a strain-1 run of 4.8k
  // grains; the counts it separates differ by 1.4-1.9x), at least 50 steps.
  choice.trial_steps =
      trial_steps
          ? trial_steps
          : std::max<std::uint64_t>(50, static_cast<std::uint64_t>(2e6 / std::max<std::size_t>(1, s.grains.size())));
  double best = 0.0;
  for (int t = 1; t <= top; ++t) {
    System trial = s;
    trial.threads = t;
    balance_rows(trial.list, t);
    advance(trial, choice.trial_steps / 5);  // warm-up: caches, the team, a rebuild
    const auto t0 = std::chrono::steady_clock::now();
    advance(trial, choice.trial_steps);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double rate = static_cast<double>(s.grains.free_count * choice.trial_steps) / std::max(seconds, 1e-9);
    choice.rates.push_back(rate);
    // A count must beat the best so far by 5% to be chosen: ties go to fewer threads.
    if (rate > 1.05 * best) best = rate, choice.threads = t;
  }
  return choice;
}

double kinetic_energy(const System& s) {
  const Grains& g = s.grains;
  double e = 0.0;
  for (std::size_t i = 0; i < g.free_count; ++i)
    e += 0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]) + 0.5 * g.omega[i] * g.omega[i] / g.inv_inertia[i];
  return e + 0.5 * s.top.mass * (s.top.vx * s.top.vx + s.top.vy * s.top.vy);
}

double elastic_energy(const System& s) {
  const Grains& g = s.grains;
  double e = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::uint32_t k = s.list.start[i]; k < s.list.start[i + 1]; ++k) {
      const std::size_t j = s.list.partner[k];
      const double dx = s.box.min_image(g.x[j] - g.x[i]), dy = g.y[j] - g.y[i];
      const double overlap = g.radius[i] + g.radius[j] - std::sqrt(dx * dx + dy * dy);
      if (overlap > 0.0) e += 0.5 * s.law.kn * overlap * overlap + 0.5 * s.law.kt * s.list.spring[k] * s.list.spring[k];
    }
  return e;
}

}  // namespace gouge::dem

#include "dem/integrator.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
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

/// The rest of a step's drift once the free grains have moved: the top wall's first half kick
/// and drift, the wall grains placed, their forces zeroed and their records packed. Returns the
/// wall grains' largest squared move since the last build.
double walls_drift(System& s, double* records) {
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
  return largest_move_sq(s.list, g, s.box, g.free_count, n);
}

/// True when some grain has moved more than half the skin since the last build, so the list
/// must be rebuilt before the step's forces.
bool list_outrun(const System& s, double moved_sq) { return moved_sq > 0.25 * s.list.skin * s.list.skin; }

/// walls_drift once the free grains have moved (their largest squared move since the last
/// build: `moved_free_sq`); true when the list must be rebuilt (list_outrun).
bool finish_drift(System& s, double moved_free_sq, double* records) {
  const double walls = walls_drift(s, records);
  return list_outrun(s, std::max(walls, moved_free_sq));
}

/// The step's end once its forces are final: the force on the top wall and its second half kick.
void finish_step(System& s) {
  sum_wall_forces(s);
  top_wall_half_kick(s);
  s.time += s.dt;
  ++s.step;
}

/// The motion pass of advance(): half steps of s.dt, forces zeroed for the next sweep, the
/// vector loops and the kernel's records when `records` is given (the avx512 kernel).
MotionPass step_pass(const System& s, double* records) {
  MotionPass pass;
  pass.h = 0.5 * s.dt;
  pass.dt = s.dt;
  pass.zero_forces = true;
  pass.vector = records != nullptr;
  pass.records = records;
  return pass;
}

/// advance on one thread: each step's forces (with the preparation's drag) and the next step's
/// kicks and drift in one sweep (contact_forces_then_move), except on the last step.
void advance_one_thread(System& s, std::uint64_t steps) {
  Grains& g = s.grains;
  const bool packed = s.workspace.kernel == ContactKernel::avx512;
  double* records = packed ? s.workspace.records() : nullptr;
  MotionPass pass = step_pass(s, records);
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

/// advance on a team of `team` threads, one persistent OpenMP team between list builds. Each
/// member sweeps its rows (list.thread_rows) and moves its own grains inside the sweep as soon
/// as their forces are final (team_sweep_then_move); at the team's first meeting the members
/// with a band sum and move it while member 0 takes the wall grains' sums, the step's end and
/// the walls' drift; at the second every member reads the same largest move and decides alike
/// whether the list is outrun. Two barriers a step. When it is, the team stops, the list is
/// rebuilt by a team of its own (rebuild_neighbours), and the team starts again at that step's
/// forces. The same operations on every grain, in the same order, as steps of step().
void advance_team(System& s, std::uint64_t steps, int team) {
  Grains& g = s.grains;
  const bool packed = s.workspace.kernel == ContactKernel::avx512;
  double* records = packed ? s.workspace.records() : nullptr;
  const auto members = static_cast<std::size_t>(team);
  // Largest squared moves of each member's grains and of the walls, by step parity: a member
  // still reading step k's while another writes step k + 1's reads the other slot.
  std::vector<double> moved[2] = {std::vector<double>(members, 0.0), std::vector<double>(members, 0.0)};
  double walls_moved[2] = {0.0, 0.0};
  std::vector<double> overlaps(members, 0.0);
  std::vector<std::size_t> contacts(members, 0);
  MotionPass pass = step_pass(s, records);
  if (s.time_team) s.team_times.member.resize(std::max(s.team_times.member.size(), members));
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point& mark) {  // seconds since `mark`, which moves to now
    const Clock::time_point now = Clock::now();
    const double seconds = std::chrono::duration<double>(now - mark).count();
    mark = now;
    return seconds;
  };
  std::uint64_t k = 0;     // the step whose forces come next
  bool at_forces = false;  // step k's kicks and drift are done
  bool records_current = packed;
  while (k < steps) {
    const TeamGrains split = team_grains(s.list, g.free_count);
    pass.x_ref = s.list.x_ref.data();
    pass.y_ref = s.list.y_ref.data();
    std::uint64_t outrun_at = steps;  // the step before whose forces the list is rebuilt
#pragma omp parallel num_threads(team)
    {
      const int me = omp_get_thread_num();
      const auto mine = static_cast<std::size_t>(me);
      const std::size_t lo = split.band_begin[mine], hi = split.own_end[mine];
      std::uint64_t at = k;
      bool go = true;
      if (!at_forces) {  // the first step's first half kick and drift
        MotionPass first = pass;
        first.finish_previous = false;
        moved[at % 2][mine] = move_grains(g, s.box, lo, hi, first);
#pragma omp barrier
#pragma omp single
        if (finish_drift(s, *std::max_element(moved[at % 2].begin(), moved[at % 2].end()), records)) outrun_at = at;
        go = outrun_at != at;         // every member reads it after the single's barrier
      } else if (!records_current) {  // a rebuild relabelled the grains: every record anew
        if (packed) {
          pack_grain_records(g.x.data(), g.y.data(), g.radius.data(), g.inv_contact_mass.data(), g.vx.data(),
                             g.vy.data(), g.omega.data(), lo, hi, records);
          if (me == 0)
            pack_grain_records(g.x.data(), g.y.data(), g.radius.data(), g.inv_contact_mass.data(), g.vx.data(),
                               g.vy.data(), g.omega.data(), g.free_count, g.size(), records);  // the walls'
        }
#pragma omp barrier
      }
      std::array<double, 4> phases{};  // this member's TeamTimes, summed locally
      Clock::time_point mark = s.time_team ? Clock::now() : Clock::time_point{};
      while (go && at < steps) {
        const bool move_next = at + 1 < steps;
        const std::size_t slot = (at + 1) % 2;  // the moves of step at + 1
        MotionPass next = pass;
        next.finish_previous = true;
        const ContactSummary c =
            team_sweep_then_move(s.law, s.dt, s.box, g, s.list, s.workspace, me, split, s.background_damping,
                                 move_next ? &next : nullptr, moved[slot][mine]);
        overlaps[mine] = std::max(overlaps[mine], c.max_overlap);
        contacts[mine] = c.contacts;
        if (s.time_team) phases[0] += since(mark);
#pragma omp barrier
        if (s.time_team) phases[1] += since(mark);
        moved[slot][mine] = std::max(
            moved[slot][mine],
            team_band_then_move(g, s.box, s.workspace, me, split, s.background_damping, move_next ? &next : nullptr));
        if (me == 0) {
          team_wall_forces(g, s.list, s.workspace);
          finish_step(s);
          if (move_next) walls_moved[slot] = walls_drift(s, records);
        }
        if (s.time_team) phases[2] += since(mark);
#pragma omp barrier
        if (s.time_team) phases[3] += since(mark);
        ++at;
        if (!move_next) {
          half_kick_range(g, lo, hi, pass.h);  // the last step's second half kick
          break;
        }
        const double largest = std::max(walls_moved[slot], *std::max_element(moved[slot].begin(), moved[slot].end()));
        if (list_outrun(s, largest)) {
          if (me == 0) outrun_at = at;
          break;
        }
      }
      if (s.time_team)
        for (std::size_t p = 0; p < phases.size(); ++p) s.team_times.member[mine][p] += phases[p];
    }
    if (outrun_at == steps) break;
    Clock::time_point mark = s.time_team ? Clock::now() : Clock::time_point{};
    rebuild_neighbours(s, team);
    if (s.time_team) s.team_times.rebuild += since(mark);
    k = outrun_at;
    at_forces = true;
    records_current = false;
  }
  double max_overlap = 0.0;
  std::size_t total = 0;
  for (std::size_t m = 0; m < members; ++m) total += contacts[m], max_overlap = std::max(max_overlap, overlaps[m]);
  s.last_contacts = {max_overlap, total};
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
  prepare_workspace(s.workspace, team);
  prepare_records(s.workspace, g.size());
  ensure_flat_rows(s.list);
  ensure_pair_masses(s.list, g);
  if (team == 1) return advance_one_thread(s, steps);
  advance_team(s, steps, team);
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
  // The counts take turns over a few rounds, their times summed: on cores busy with other work
  // a team's speed swings (its members must run at once), and one stretch of it alone chose
  // two threads 1.5-1.9x faster than one where whole runs on two were 4.7x slower.
  constexpr std::uint64_t rounds = 4;
  const std::uint64_t per_round = std::max<std::uint64_t>(1, choice.trial_steps / rounds);
  std::vector<System> trials;
  for (int t = 1; t <= top; ++t) {
    trials.push_back(s);
    trials.back().threads = t;
    balance_rows(trials.back().list, t);
    advance(trials.back(), choice.trial_steps / 5);  // warm-up: caches, the team, a rebuild
  }
  std::vector<double> seconds(static_cast<std::size_t>(top), 0.0);
  for (std::uint64_t r = 0; r < rounds; ++r)
    for (int t = 1; t <= top; ++t) {
      const auto t0 = std::chrono::steady_clock::now();
      advance(trials[static_cast<std::size_t>(t - 1)], per_round);
      seconds[static_cast<std::size_t>(t - 1)] +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  choice.trial_steps = per_round * rounds;
  double best = 0.0;
  for (int t = 1; t <= top; ++t) {
    const double rate = static_cast<double>(s.grains.free_count * choice.trial_steps) /
                        std::max(seconds[static_cast<std::size_t>(t - 1)], 1e-9);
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

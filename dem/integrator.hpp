#pragma once
// Velocity Verlet for grains (translation and rotation) and the rigid top wall.
//
// One step (dt):
//   half_kick     v += dt/2 F/m, w += dt/2 T/I for free grains; the top wall likewise
//   drift         x += dt v (x wrapped into [0, L)); wall grains follow their wall
//   neighbours    rebuild the Verlet list only when a grain moved more than skin/2
//   contacts      F, T from Eqs. 1-2 (springs advance with the half-step velocities)
//   walls         sum contact forces on the top wall, add -N L in y and, for SBC, tau L in x
//   half_kick
// RBC holds the top wall's x velocity at V; its y motion is free under the normal load.
#include "dem/system.hpp"

namespace gouge::dem {

/// Place the wall grains where their walls are and give them their wall's velocity.
void sync_wall_grains(System& s);
/// Fold the top wall's travel into its grains' offsets and zero it (positions unchanged).
void rebase_top_wall(System& s);
/// Zero forces and rebuild the list, then compute forces: call once before the first step.
void initialise_forces(System& s);
/// Advance by one step.
void step(System& s, ContactRecord* record = nullptr);
/// Advance by `steps` steps, each grain's kicks and drift taken inside the contact sweep as
/// soon as its force is final: on one thread contact_forces_then_move; with several, inside one
/// persistent OpenMP team (no fork-join per step, two barriers a step), each member moving the
/// grains only its rows reach inside its sweep and the rest once the team has met
/// (team_sweep_then_move). Either way the arithmetic of
/// `steps` calls of step(), in the same order (the same bits). s.last_contacts then holds the
/// largest overlap over all the steps.
void advance(System& s, std::uint64_t steps);

/// The thread count that steps this system fastest, from a short trial on copies of it (the
/// system itself is not touched): 1 .. min(max_threads, processors).
struct ThreadChoice {
  int threads = 1;
  std::uint64_t trial_steps = 0;
  std::vector<double> rates;  ///< particle-steps per second for 1, 2, ... threads
};
ThreadChoice fastest_thread_count(const System& s, int max_threads = 2, std::uint64_t trial_steps = 0);

/// Translational + rotational kinetic energy of free grains plus the top wall's.
double kinetic_energy(const System& s);
/// Energy stored in the normal and tangential springs of current contacts.
double elastic_energy(const System& s);

}  // namespace gouge::dem

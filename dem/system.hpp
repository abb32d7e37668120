#pragma once
// The complete state of a shear cell: grains, walls, loading, contact histories, clock.
// Everything a checkpoint must hold lives here (plus the run's measurement accumulators).
#include <array>
#include <cstdint>
#include <vector>

#include "dem/box.hpp"
#include "dem/contact_forces.hpp"
#include "dem/contact_law.hpp"
#include "dem/grains.hpp"
#include "dem/neighbour_list.hpp"

namespace gouge::dem {

enum class LoadingMode { rate, stress };

/// Boundary loading of the top wall (paper Sect. 2).
struct Loading {
  LoadingMode mode = LoadingMode::rate;
  double normal_stress = 1e-4;  ///< N: the wall is pushed down by F_y = -N L
  double wall_velocity = 1e-3;  ///< V, imposed top-wall x velocity (RBC)
  double shear_stress = 0.0;    ///< tau, applied force F_x = tau L (SBC)
};

/// The top wall: one rigid body made of glued grains, translating only.
struct TopWall {
  double displacement_x = 0.0;                ///< x travelled since the shear started (unwrapped)
  double y = 0.0;                             ///< height of its grains' centre line
  double vx = 0.0, vy = 0.0;                  ///< body velocity
  double mass = 0.0;                          ///< sum of its grains' masses
  std::vector<double> offset_x;               ///< each grain's x at displacement 0
  double contact_fx = 0.0, contact_fy = 0.0;  ///< force from contacts with the layer
};

/// Where a team's members spent advance()'s steps, summed, when System::time_team is set (a
/// diagnosis for the benchmark: a steady clock read at each phase's end by each member): per
/// member, seconds in its sweeps, at the first barrier, in its band and the walls, at the
/// second barrier; and seconds in the list's rebuilds between the team's stretches.
struct TeamTimes {
  std::vector<std::array<double, 4>> member;
  double rebuild = 0.0;
};

struct System {
  Grains grains;
  Box box;
  LinearSpringDashpot law;
  NeighbourList list;
  ForceWorkspace workspace;
  Loading loading;
  TopWall top;
  double bottom_y = 0.0;  ///< height of the bottom wall's centre line
  double dt = 0.08;
  double time = 0.0;
  std::uint64_t step = 0;
  int threads = 1;
  double background_damping = 0.0;  ///< viscous drag rate on free grains; preparation only
  /// Neighbour rebuilds between spatial sorts of the free grains (spatial_sort.hpp); 0: never.
  /// Not a scene key: the default is always used (the benchmark compares it with 0).
  std::uint64_t sort_every = 20;
  ContactSummary last_contacts;
  bool time_team = false;  ///< sum a team's phases into team_times (a diagnosis; not checkpointed)
  TeamTimes team_times;

  double thickness() const { return top.y - bottom_y; }
};

}  // namespace gouge::dem

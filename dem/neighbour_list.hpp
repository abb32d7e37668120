#pragma once
// Verlet neighbour list with a skin, built from a cell grid, stored as compressed rows.
// Each pair appears once, under its lower index; wall-wall pairs are never listed. Every
// entry carries its contact's tangential spring lambda (Eq. 2), which survives rebuilds
// for pairs still listed. The list is rebuilt only when some grain has moved more than half
// the skin since the last build.
#include <cstdint>
#include <vector>

#include "dem/box.hpp"
#include "dem/grain_motion.hpp"
#include "dem/grains.hpp"

namespace gouge::dem {

struct NeighbourList {
  double skin = 0.3;                   ///< extra distance beyond contact, d
  std::vector<std::uint32_t> start;    ///< row starts, size n + 1
  std::vector<std::uint32_t> partner;  ///< j for each entry (j > i)
  std::vector<std::uint32_t> row;      ///< i for each entry (the flat form of `start`)
  std::vector<double> spring;          ///< lambda for each entry; 0 when not in contact
  /// Each entry's effective mass 1 / (1/m_i + 1/m_j) (inverse contact masses: a wall's grains
  /// move with their wall), computed at the build as the contact law computes it: the avx512
  /// kernel reads it instead of dividing every step. Not stored in checkpoints.
  std::vector<double> pair_mass;
  std::uint64_t pair_mass_build = 0;       ///< the build pair_mass belongs to
  std::vector<double> x_ref, y_ref;        ///< positions at the last build
  std::vector<std::uint32_t> thread_rows;  ///< row boundaries that balance the rows' cost over threads
  /// For each part of thread_rows: one past the largest grain its rows touch (the part's own
  /// rows and their partners); a part's force buffer is zero beyond it.
  std::vector<std::uint32_t> thread_reach;
  std::uint64_t builds = 0;
};

/// Largest squared displacement since the last build over grains [begin, end).
inline double largest_move_sq(const NeighbourList& list, const Grains& grains, const Box& box, std::size_t begin,
                              std::size_t end) {
  return largest_move_sq_range(grains.x.data(), grains.y.data(), list.x_ref.data(), list.y_ref.data(), box, begin, end);
}

/// Fill `row` from `start`, and `thread_reach` from thread_rows, when they do not match the
/// entries (a list built elsewhere, or read from a checkpoint, which stores only the rows).
void ensure_flat_rows(NeighbourList& list);

/// Fill `pair_mass` for the current entries when it is not this build's (a list read from a
/// checkpoint); needs the flat rows (ensure_flat_rows).
void ensure_pair_masses(NeighbourList& list, const Grains& grains);

/// True when some grain has moved more than skin/2 since the last build (or none was made).
bool needs_rebuild(const NeighbourList& list, const Grains& grains, const Box& box);

/// Rebuild from scratch with a cell grid, keeping the springs of pairs that stay listed,
/// and split rows into `threads` parts of equal cost (balance_rows).
void build_neighbour_list(NeighbourList& list, const Grains& grains, const Box& box, int threads);

/// The contact loop's cost of one row, in units of one listed entry: every entry takes a lane of
/// the kernel's blocks, each touching one also the scatter of its forces and torques, and each
/// row its row sums. Cycle counts of each member of a team of two on the paper's scene gave
/// about 8 cycles an entry and 33 more a touching pair; weights 3 and 4 ran equally fast (the
/// split by entries alone left the member with more touching pairs ~15% longer in the loop).
inline double row_cost(std::size_t entries, std::size_t touching) {
  return static_cast<double>(entries) + 3.0 * static_cast<double>(touching) + 0.5;
}

/// What a member after the first pays for each of its listed rows beyond row_cost, in the same
/// units: it scatters into its own force buffer and adds that buffer to the grains' forces as
/// its rows finish (team_sweep_then_move). Each member's time in its sweeps, two threads on the
/// paper's scene: without it the second member took 3-5% longer (two runs); with 0.3 the two
/// were within 0.7-2.2% either way (three runs), with 0.6 the first took 8-10% longer.
inline constexpr double buffer_sum_cost = 0.3;

/// Split the rows of an existing list into `threads` parts of equal cost (row_cost), without
/// rebuilding: the entries, their springs and the reference positions are left as they are
/// (a resumed run on another thread count keeps every contact's history).
void balance_rows(NeighbourList& list, int threads);

/// All pairs within contact distance + skin by brute force, as (i, j) with i < j; for tests.
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Grains& grains, const Box& box,
                                                                       double skin);

}  // namespace gouge::dem

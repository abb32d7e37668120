#pragma once
// The per-grain loops of velocity Verlet (integrator.hpp) over a range of free grains, and the
// largest move since the last neighbour build. Plain elementwise loops, built twice (for
// AVX-512 and for any x86-64, picked at load time): the same operations in the same order, so
// both give bitwise the same numbers (no fused multiply-add: -ffp-contract=off).
#include <cstddef>

#include "dem/box.hpp"
#include "dem/grains.hpp"

namespace gouge::dem {

/// v += h F/m, w += h T/I for grains [lo, hi) (h = dt/2).
void half_kick_range(Grains& grains, std::size_t lo, std::size_t hi, double h);
/// x += dt v (x wrapped into [0, L)), y += dt v_y for grains [lo, hi).
void drift_range(Grains& grains, const Box& box, std::size_t lo, std::size_t hi, double dt);
/// The preparation's viscous drag on grains [lo, hi) from their half-step velocities:
/// F -= c m v, T -= c w / (1/I), with c = `damping`.
void damp_range(Grains& grains, std::size_t lo, std::size_t hi, double damping);
/// The largest squared displacement of grains [lo, hi) from (x_ref, y_ref), x periodic.
double largest_move_sq_range(const double* x, const double* y, const double* x_ref, const double* y_ref, const Box& box,
                             std::size_t lo, std::size_t hi);

/// One pass over grains [lo, hi) between two force evaluations of velocity Verlet: (when
/// `finish_previous`) the previous step's second half kick, this step's first half kick and
/// drift, then (when `records` is not null) the grains' contact-kernel records
/// (contact_kernel.hpp), the forces zeroed for the next evaluation (when `zero_forces`), and
/// the largest squared move since (x_ref, y_ref). The same operations, per grain and in order,
/// as half_kick_range (twice), drift_range, pack_grain_records and largest_move_sq_range, in
/// one sweep through memory.
struct MotionPass {
  double h = 0.0, dt = 0.0;  ///< the half step and the step
  bool finish_previous = false;
  bool zero_forces = false;
  bool vector = false;  ///< AVX-512, eight grains at a time (only where avx512_available())
  double* records = nullptr;
  const double *x_ref = nullptr, *y_ref = nullptr;
};
double move_grains(Grains& grains, const Box& box, std::size_t lo, std::size_t hi, const MotionPass& pass);

}  // namespace gouge::dem

#include "dem/grain_motion.hpp"

#include <cmath>

namespace gouge::dem {

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define GOUGE_CLONES __attribute__((target_clones("avx512f", "default")))
#else
#define GOUGE_CLONES
#endif

GOUGE_CLONES void half_kick_range(Grains& g, std::size_t lo, std::size_t hi, double h) {
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict w = g.omega.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict tq = g.torque.data();
  const double* __restrict im = g.inv_mass.data();
  const double* __restrict ii = g.inv_inertia.data();
  for (std::size_t i = lo; i < hi; ++i) {
    vx[i] += h * fx[i] * im[i];
    vy[i] += h * fy[i] * im[i];
    w[i] += h * tq[i] * ii[i];
  }
}

GOUGE_CLONES void drift_range(Grains& g, const Box& box, std::size_t lo, std::size_t hi, double dt) {
  double* __restrict x = g.x.data();
  double* __restrict y = g.y.data();
  const double* __restrict vx = g.vx.data();
  const double* __restrict vy = g.vy.data();
  const double length = box.length;
  for (std::size_t i = lo; i < hi; ++i) {
    // Box::wrap, written out so that it vectorises.
    double xi = x[i] + dt * vx[i];
    xi -= length * std::floor(xi / length);
    x[i] = xi >= length ? xi - length : xi;
    y[i] += dt * vy[i];
  }
}

GOUGE_CLONES double largest_move_sq_range(const double* __restrict x, const double* __restrict y,
                                          const double* __restrict x_ref, const double* __restrict y_ref,
                                          const Box& box, std::size_t lo, std::size_t hi) {
  const double half = 0.5 * box.length, length = box.length;
  double worst = 0.0;
  for (std::size_t i = lo; i < hi; ++i) {
    double dx = x[i] - x_ref[i];
    dx = dx > half ? dx - length : (dx < -half ? dx + length : dx);  // Box::min_image
    const double dy = y[i] - y_ref[i];
    const double d = dx * dx + dy * dy;
    worst = d > worst ? d : worst;
  }
  return worst;
}

}  // namespace gouge::dem

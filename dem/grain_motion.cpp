#include "dem/grain_motion.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

#include "dem/contact_kernel.hpp"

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

void damp_range(Grains& g, std::size_t lo, std::size_t hi, double damping) {
  for (std::size_t i = lo; i < hi; ++i) {
    g.fx[i] -= damping * g.mass[i] * g.vx[i];
    g.fy[i] -= damping * g.mass[i] * g.vy[i];
    g.torque[i] -= damping * g.omega[i] / g.inv_inertia[i];
  }
}

namespace {

/// move_grains one grain at a time.
double move_grains_scalar(Grains& g, const Box& box, std::size_t lo, std::size_t hi, const MotionPass& p) {
  if (lo >= hi) return 0.0;
  if (p.finish_previous) half_kick_range(g, lo, hi, p.h);
  half_kick_range(g, lo, hi, p.h);
  drift_range(g, box, lo, hi, p.dt);
  if (p.records)
    pack_grain_records(g.x.data(), g.y.data(), g.radius.data(), g.inv_contact_mass.data(), g.vx.data(), g.vy.data(),
                       g.omega.data(), lo, hi, p.records);
  if (p.zero_forces)
    for (auto* v : {&g.fx, &g.fy, &g.torque}) std::fill(v->begin() + lo, v->begin() + hi, 0.0);
  return largest_move_sq_range(g.x.data(), g.y.data(), p.x_ref, p.y_ref, box, lo, hi);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define GOUGE_AVX512_MOTION 1
// GCC 12's AVX-512 headers start some intrinsics from _mm512_undefined_pd() (GCC bug 105593).
#pragma GCC diagnostic push
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

/// Eight grains' fields (one vector each, field f in in[f]) as eight records, transposed.
__attribute__((target("avx512f"))) inline void store_records(const __m512d in[record_field::size], double* out) {
  __m512d t[8];
  for (unsigned p = 0; p < 4; ++p) {
    t[2 * p] = _mm512_unpacklo_pd(in[2 * p], in[2 * p + 1]);
    t[2 * p + 1] = _mm512_unpackhi_pd(in[2 * p], in[2 * p + 1]);
  }
  const __m512i low_lanes = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i high_lanes = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  __m512d u[8];
  for (unsigned h = 0; h < 2; ++h)
    for (unsigned odd = 0; odd < 2; ++odd) {
      const __m512d a = t[4 * h + odd], b = t[4 * h + 2 + odd];
      u[4 * h + 2 * odd] = _mm512_permutex2var_pd(a, low_lanes, b);
      u[4 * h + 2 * odd + 1] = _mm512_permutex2var_pd(a, high_lanes, b);
    }
  // The transpose is its own inverse: u as in contact_kernel.cpp's load, with fields and grains
  // swapped.
  const unsigned grain_of[4] = {0, 2, 1, 3};
  for (unsigned q = 0; q < 4; ++q) {
    _mm512_store_pd(out + grain_of[q] * record_field::size, _mm512_shuffle_f64x2(u[q], u[4 + q], 0x44));
    _mm512_store_pd(out + (grain_of[q] + 4) * record_field::size, _mm512_shuffle_f64x2(u[q], u[4 + q], 0xEE));
  }
}

__attribute__((target("avx512f"))) double move_grains_avx512(Grains& g, const Box& box, std::size_t lo, std::size_t hi,
                                                             const MotionPass& p) {
  const __m512d vh = _mm512_set1_pd(p.h), vdt = _mm512_set1_pd(p.dt), length = _mm512_set1_pd(box.length);
  const __m512d zero = _mm512_setzero_pd();
  double* records = p.records;
  const double *x_ref = p.x_ref, *y_ref = p.y_ref;
  const bool finish_previous = p.finish_previous;
  const __m512d half_length = _mm512_set1_pd(0.5 * box.length), minus_half_length = _mm512_set1_pd(-(0.5 * box.length));
  double *x = g.x.data(), *y = g.y.data(), *vx = g.vx.data(), *vy = g.vy.data(), *w = g.omega.data();
  double *fx = g.fx.data(), *fy = g.fy.data(), *tq = g.torque.data();
  const double *im = g.inv_mass.data(), *ii = g.inv_inertia.data(), *rad = g.radius.data(),
               *icm = g.inv_contact_mass.data();
  __m512d worst = _mm512_setzero_pd();
  std::size_t i = lo;
  // Records are stored whole, eight at a time: start on a multiple of 8 grains.
  const std::size_t head = std::min(hi, (lo + 7) / 8 * 8);
  double tail_worst = move_grains_scalar(g, box, lo, head, p);
  for (i = head; i + 8 <= hi; i += 8) {
    const __m512d kick_x = _mm512_mul_pd(_mm512_mul_pd(vh, _mm512_loadu_pd(fx + i)), _mm512_loadu_pd(im + i));
    const __m512d kick_y = _mm512_mul_pd(_mm512_mul_pd(vh, _mm512_loadu_pd(fy + i)), _mm512_loadu_pd(im + i));
    const __m512d kick_w = _mm512_mul_pd(_mm512_mul_pd(vh, _mm512_loadu_pd(tq + i)), _mm512_loadu_pd(ii + i));
    __m512d u = _mm512_loadu_pd(vx + i), v = _mm512_loadu_pd(vy + i), o = _mm512_loadu_pd(w + i);
    if (finish_previous) {
      u = _mm512_add_pd(u, kick_x);
      v = _mm512_add_pd(v, kick_y);
      o = _mm512_add_pd(o, kick_w);
    }
    u = _mm512_add_pd(u, kick_x);
    v = _mm512_add_pd(v, kick_y);
    o = _mm512_add_pd(o, kick_w);
    if (p.zero_forces) {
      _mm512_storeu_pd(fx + i, zero);
      _mm512_storeu_pd(fy + i, zero);
      _mm512_storeu_pd(tq + i, zero);
    }
    // Drift, x wrapped as Box::wrap.
    __m512d xi = _mm512_add_pd(_mm512_loadu_pd(x + i), _mm512_mul_pd(vdt, u));
    xi = _mm512_sub_pd(xi, _mm512_mul_pd(length, _mm512_roundscale_pd(_mm512_div_pd(xi, length),
                                                                      _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)));
    xi = _mm512_mask_sub_pd(xi, _mm512_cmp_pd_mask(xi, length, _CMP_GE_OQ), xi, length);
    const __m512d yi = _mm512_add_pd(_mm512_loadu_pd(y + i), _mm512_mul_pd(vdt, v));
    _mm512_storeu_pd(vx + i, u);
    _mm512_storeu_pd(vy + i, v);
    _mm512_storeu_pd(w + i, o);
    _mm512_storeu_pd(x + i, xi);
    _mm512_storeu_pd(y + i, yi);
    if (records) {
      const __m512d fields[record_field::size] = {xi, yi,  _mm512_loadu_pd(rad + i), _mm512_loadu_pd(icm + i), u, v,
                                                  o,  zero};
      store_records(fields, records + i * record_field::size);
    }
    // The move since the last build, dx by Box::min_image.
    __m512d dx = _mm512_sub_pd(xi, _mm512_loadu_pd(x_ref + i));
    const __mmask8 down = _mm512_cmp_pd_mask(dx, half_length, _CMP_GT_OQ);
    const __mmask8 up = _mm512_cmp_pd_mask(dx, minus_half_length, _CMP_LT_OQ);
    dx = _mm512_mask_sub_pd(dx, down, dx, length);
    dx = _mm512_mask_add_pd(dx, up, dx, length);
    const __m512d dy = _mm512_sub_pd(yi, _mm512_loadu_pd(y_ref + i));
    const __m512d d = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    worst = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(d, worst, _CMP_GT_OQ), worst, d);
  }
  const double rest = move_grains_scalar(g, box, i, hi, p);
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, worst);
  for (double d : lanes) tail_worst = d > tail_worst ? d : tail_worst;
  return rest > tail_worst ? rest : tail_worst;
}
#pragma GCC diagnostic pop
#endif

}  // namespace

double move_grains(Grains& g, const Box& box, std::size_t lo, std::size_t hi, const MotionPass& p) {
#ifdef GOUGE_AVX512_MOTION
  if (p.vector) return move_grains_avx512(g, box, lo, hi, p);
#endif
  return move_grains_scalar(g, box, lo, hi, p);
}

}  // namespace gouge::dem

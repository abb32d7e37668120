#include "dem/contact_kernel.hpp"

#include <immintrin.h>

#include <stdexcept>

// GCC 12's AVX-512 headers start some intrinsics from _mm512_undefined_pd(), which its
// -Wmaybe-uninitialized reports (GCC bug 105593); the values are all defined.
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace gouge::dem {

bool avx512_available() {
#if defined(__x86_64__) && defined(__GNUC__)
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#else
  return false;
#endif
}

ContactKernel resolve_kernel(ContactKernel requested) {
  if (requested == ContactKernel::automatic) return avx512_available() ? ContactKernel::avx512 : ContactKernel::scalar;
  if (requested == ContactKernel::avx512 && !avx512_available())
    throw std::invalid_argument("kernel = avx512: this CPU lacks AVX-512F/DQ (allowed here: scalar, automatic)");
  return requested;
}

std::string kernel_name(ContactKernel kernel) {
  switch (kernel) {
    case ContactKernel::scalar:
      return "scalar";
    case ContactKernel::avx512:
      return "avx512";
    default:
      return "automatic";
  }
}

ContactKernel parse_kernel(const std::string& name) {
  if (name == "scalar") return ContactKernel::scalar;
  if (name == "avx512") return ContactKernel::avx512;
  if (name == "automatic" || name == "auto") return ContactKernel::automatic;
  throw std::invalid_argument("kernel = \"" + name + "\": allowed values scalar, avx512, automatic");
}

void pack_grain_records(const double* x, const double* y, const double* radius, const double* inv_contact_mass,
                        const double* vx, const double* vy, const double* omega, std::size_t lo, std::size_t hi,
                        double* records) {
  for (std::size_t i = lo; i < hi; ++i) {
    double* r = records + i * record_field::size;
    r[record_field::x] = x[i];
    r[record_field::y] = y[i];
    r[record_field::radius] = radius[i];
    r[record_field::inv_contact_mass] = inv_contact_mass[i];
    r[record_field::vx] = vx[i];
    r[record_field::vy] = vy[i];
    r[record_field::omega] = omega[i];
    r[record_field::unused] = 0.0;
  }
}

#if defined(__x86_64__) && defined(__GNUC__)

namespace {

constexpr unsigned lanes = 8;

/// The forces of one block of lanes, parked for the ordered scatter.
struct alignas(64) LaneForces {
  double fx[lanes], fy[lanes], torque_i[lanes], torque_j[lanes];
};

/// Row-local sums of grain i's forces, added to the grain when its row ends, exactly as the
/// scalar kernel does (rows are walked in order, and no later row touches grain i).
struct RowSums {
  std::uint32_t grain = UINT32_MAX;
  double fx = 0.0, fy = 0.0, torque = 0.0;
  void flush(const KernelOutputs& out) {
    if (grain == UINT32_MAX) return;
    out.fx[grain] += fx;
    out.fy[grain] += fy;
    out.torque[grain] += torque;
  }
};

/// The records of eight grains, transposed: field f of grain `index[l]` in lane l of out[f].
__attribute__((target("avx512f"))) inline void load_transposed(const double* records, const std::uint32_t* index,
                                                               __m512d out[record_field::size]) {
  __m512d r[8];
  for (unsigned l = 0; l < 8; ++l) r[l] = _mm512_load_pd(records + std::size_t{index[l]} * record_field::size);
  // Three stages of an 8 x 8 transpose: pairs within 128-bit lanes, then lanes, then halves.
  __m512d t[8];
  for (unsigned p = 0; p < 4; ++p) {
    t[2 * p] = _mm512_unpacklo_pd(r[2 * p], r[2 * p + 1]);      // fields 0 2 4 6 of grains 2p, 2p+1
    t[2 * p + 1] = _mm512_unpackhi_pd(r[2 * p], r[2 * p + 1]);  // fields 1 3 5 7
  }
  const __m512i low_lanes = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i high_lanes = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  __m512d u[8];
  for (unsigned h = 0; h < 2; ++h)  // grains 0-3, 4-7
    for (unsigned odd = 0; odd < 2; ++odd) {
      const __m512d a = t[4 * h + odd], b = t[4 * h + 2 + odd];
      u[4 * h + 2 * odd] = _mm512_permutex2var_pd(a, low_lanes, b);       // fields (0|1) and (4|5)
      u[4 * h + 2 * odd + 1] = _mm512_permutex2var_pd(a, high_lanes, b);  // fields (2|3) and (6|7)
    }
  // u[0]: f0 (g0-3) | f4 (g0-3); u[1]: f2 | f6; u[2]: f1 | f5; u[3]: f3 | f7; u[4..7] the same for g4-7.
  const unsigned field_of[4] = {0, 2, 1, 3};
  for (unsigned q = 0; q < 4; ++q) {
    out[field_of[q]] = _mm512_shuffle_f64x2(u[q], u[4 + q], 0x44);      // low halves: f0 / f2 / f1 / f3
    out[field_of[q] + 4] = _mm512_shuffle_f64x2(u[q], u[4 + q], 0xEE);  // high halves: f4 / f6 / f5 / f7
  }
}

/// What a block of lanes needs from its grains and the list (its effective masses), and its
/// geometry up to 1 / distance: the long chains of the block (loads, square root, division). The kernel computes the
/// next block's front before it finishes the current one, so that this chain runs while the current block's forces are
/// scattered (one entry at a time, with branches the CPU cannot predict).
struct Front {
  __m512d vxi, vxj, vyi, vyj, wi, wj, m_eff, ri, rj, dx, dy, dist, inv_dist;
  __mmask8 valid, touch;
};

__attribute__((target("avx512f,avx512dq"))) inline Front front_of(const KernelInputs& in, std::uint32_t base,
                                                                  std::uint32_t end) {
  Front f;
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const unsigned count = end - base < lanes ? end - base : lanes;
  f.valid = static_cast<__mmask8>(count == lanes ? 0xFF : (1u << count) - 1u);
  const std::uint32_t* index_i = in.row + base;
  const std::uint32_t* index_j = in.partner + base;
  std::uint32_t tail_i[lanes], tail_j[lanes];
  if (count < lanes) {  // pad the tail with the first entry's grains (read, never written)
    for (unsigned l = 0; l < lanes; ++l) {
      tail_i[l] = in.row[base + (l < count ? l : 0)];
      tail_j[l] = in.partner[base + (l < count ? l : 0)];
    }
    index_i = tail_i;
    index_j = tail_j;
  }
  __m512d gi[record_field::size], gj[record_field::size];
  const std::uint32_t first_row = index_i[0];
  if (count == lanes && index_i[lanes - 1] - first_row < lanes && first_row + lanes <= in.grains) {
    // Rows within 8 consecutive grains (rows are sorted): lane l takes grain first_row + offset_l.
    const __m512i offset = _mm512_cvtepu32_epi64(_mm256_sub_epi32(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(index_i)), _mm256_set1_epi32(static_cast<int>(first_row))));
    for (unsigned fd = 0; fd < record_field::unused; ++fd)
      gi[fd] = _mm512_permutexvar_pd(offset, _mm512_loadu_pd(in.fields[fd] + first_row));
    gi[record_field::unused] = zero;
  } else {
    load_transposed(in.records, index_i, gi);
  }
  load_transposed(in.records, index_j, gj);
  const __m512d length = _mm512_set1_pd(in.box_length);
  const __m512d half_length = _mm512_set1_pd(0.5 * in.box_length);
  const __m512d minus_half_length = _mm512_set1_pd(-(0.5 * in.box_length));
  // Minimum image: dx > L/2 -> dx - L, else dx < -L/2 -> dx + L (the tests on the raw dx).
  __m512d dx = _mm512_sub_pd(gj[record_field::x], gi[record_field::x]);
  const __mmask8 wrap_down = _mm512_cmp_pd_mask(dx, half_length, _CMP_GT_OQ);
  const __mmask8 wrap_up = _mm512_cmp_pd_mask(dx, minus_half_length, _CMP_LT_OQ);
  dx = _mm512_mask_sub_pd(dx, wrap_down, dx, length);
  f.dx = _mm512_mask_add_pd(dx, wrap_up, dx, length);
  f.dy = _mm512_sub_pd(gj[record_field::y], gi[record_field::y]);
  f.ri = gi[record_field::radius];
  f.rj = gj[record_field::radius];
  const __m512d reach = _mm512_add_pd(f.ri, f.rj);
  const __m512d dist_sq = _mm512_add_pd(_mm512_mul_pd(f.dx, f.dx), _mm512_mul_pd(f.dy, f.dy));
  // Touching unless dist_sq >= reach^2 (a NaN distance counts as touching, as in the scalar loop).
  f.touch = _mm512_mask_cmp_pd_mask(f.valid, dist_sq, _mm512_mul_pd(reach, reach), _CMP_NGE_UQ);
  // Every lane's square root and quotient (used only where it touches: the same values).
  f.dist = _mm512_sqrt_pd(dist_sq);
  f.inv_dist = _mm512_div_pd(one, f.dist);
  f.vxi = gi[record_field::vx], f.vxj = gj[record_field::vx];
  f.vyi = gi[record_field::vy], f.vyj = gj[record_field::vy];
  f.wi = gi[record_field::omega], f.wj = gj[record_field::omega];
  f.m_eff = _mm512_mask_loadu_pd(zero, f.valid, in.pair_mass + base);  // 1 / (1/m_i + 1/m_j), from the build
  return f;
}

}  // namespace

// Every operation below mirrors one of contact_forces.cpp's scalar loop and contact_law.hpp,
// in the same order and with the same operands (no FMA: -ffp-contract=off).
__attribute__((target("avx512f,avx512dq"))) KernelResult avx512_contact_entries(const LinearSpringDashpot& law,
                                                                                const KernelInputs& in,
                                                                                std::uint32_t begin, std::uint32_t end,
                                                                                const KernelOutputs& out) {
  const __m512d zero = _mm512_setzero_pd(), half = _mm512_set1_pd(0.5);
  const __m512d sign = _mm512_set1_pd(-0.0);
  const __m512d kn = _mm512_set1_pd(law.kn), kt = _mm512_set1_pd(law.kt), gamma_n = _mm512_set1_pd(law.gamma_n),
                gamma_t = _mm512_set1_pd(law.gamma_t), mu_g = _mm512_set1_pd(law.mu_g), dt = _mm512_set1_pd(in.dt);
  const bool stiff_tangent = law.kt > 0.0;
  LaneForces parked;
  RowSums row;
  __m512d max_ratio = zero;
  std::size_t contacts = 0;
  Front current = begin < end ? front_of(in, begin, end) : Front{};
  for (std::uint32_t base = begin; base < end; base += lanes) {
    const Front f = current;
    if (base + lanes < end) current = front_of(in, base + lanes, end);  // the next block's chain, now
    const __mmask8 valid = f.valid, touch = f.touch;
    const __m512d ri = f.ri, rj = f.rj, dx = f.dx, dy = f.dy;
    const __m512d reach = _mm512_add_pd(ri, rj);
    __m512d new_spring = zero, record_x = zero, record_y = zero;
    if (touch) {
      const __m512d vxi = f.vxi, vxj = f.vxj, vyi = f.vyi, vyj = f.vyj, wi = f.wi, wj = f.wj;
      const __m512d m_eff = f.m_eff, dist = f.dist, inv_dist = f.inv_dist;
      const __m512d spring = _mm512_mask_loadu_pd(zero, valid, in.spring + base);
      const __m512d nx = _mm512_mul_pd(dx, inv_dist), ny = _mm512_mul_pd(dy, inv_dist);
      const __m512d overlap = _mm512_sub_pd(reach, dist);
      const __m512d dvx = _mm512_sub_pd(vxj, vxi), dvy = _mm512_sub_pd(vyj, vyi);
      const __m512d normal_speed = _mm512_add_pd(_mm512_mul_pd(dvx, nx), _mm512_mul_pd(dvy, ny));
      const __m512d half_overlap = _mm512_mul_pd(half, overlap);
      const __m512d arm_i = _mm512_sub_pd(ri, half_overlap), arm_j = _mm512_sub_pd(rj, half_overlap);
      const __m512d tangential_speed =
          _mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(_mm512_xor_pd(dvx, sign), ny), _mm512_mul_pd(dvy, nx)),
                        _mm512_add_pd(_mm512_mul_pd(arm_i, wi), _mm512_mul_pd(arm_j, wj)));
      // Eq. 1, clamped at zero unless attraction is allowed.
      const __m512d raw_normal =
          _mm512_sub_pd(_mm512_mul_pd(kn, overlap), _mm512_mul_pd(_mm512_mul_pd(gamma_n, m_eff), normal_speed));
      const __m512d fn = law.allow_attraction
                             ? raw_normal
                             : _mm512_mask_blend_pd(_mm512_cmp_pd_mask(raw_normal, zero, _CMP_GT_OQ), zero, raw_normal);
      // Eq. 2 with the Coulomb cap.
      const __m512d tangential_damping = _mm512_mul_pd(_mm512_mul_pd(gamma_t, m_eff), tangential_speed);
      const __m512d lambda = _mm512_add_pd(spring, _mm512_mul_pd(tangential_speed, dt));
      const __m512d trial = _mm512_add_pd(_mm512_mul_pd(kt, lambda), tangential_damping);
      const __m512d cap = _mm512_mul_pd(mu_g, _mm512_mask_blend_pd(_mm512_cmp_pd_mask(fn, zero, _CMP_GT_OQ), zero, fn));
      const __mmask8 within = _mm512_cmp_pd_mask(_mm512_andnot_pd(sign, trial), cap, _CMP_LE_OQ);
      const __m512d capped = _mm512_or_pd(_mm512_andnot_pd(sign, cap), _mm512_and_pd(sign, trial));
      const __m512d slid = stiff_tangent ? _mm512_div_pd(_mm512_sub_pd(capped, tangential_damping), kt) : zero;
      const __m512d ft = _mm512_mask_blend_pd(within, capped, trial);
      const __m512d displacement = _mm512_mask_blend_pd(within, slid, lambda);
      const __m512d minus_fn = _mm512_xor_pd(fn, sign);
      const __m512d fix = _mm512_sub_pd(_mm512_mul_pd(minus_fn, nx), _mm512_mul_pd(ft, ny));
      const __m512d fiy = _mm512_add_pd(_mm512_mul_pd(minus_fn, ny), _mm512_mul_pd(ft, nx));
      _mm512_store_pd(parked.fx, fix);
      _mm512_store_pd(parked.fy, fiy);
      _mm512_store_pd(parked.torque_i, _mm512_mul_pd(arm_i, ft));
      _mm512_store_pd(parked.torque_j, _mm512_mul_pd(arm_j, ft));
      new_spring = _mm512_mask_blend_pd(touch, zero, displacement);
      record_x = _mm512_mask_blend_pd(touch, zero, fix);
      record_y = _mm512_mask_blend_pd(touch, zero, fiy);
      const __m512d ratio = _mm512_div_pd(overlap, reach);
      max_ratio = _mm512_mask_blend_pd(_mm512_mask_cmp_pd_mask(touch, max_ratio, ratio, _CMP_LT_OQ), max_ratio, ratio);
      contacts += static_cast<std::size_t>(__builtin_popcount(touch));
    }
    _mm512_mask_storeu_pd(in.spring + base, valid, new_spring);
    if (out.record_fx) {
      _mm512_mask_storeu_pd(out.record_fx + base, valid, record_x);
      _mm512_mask_storeu_pd(out.record_fy + base, valid, record_y);
    }
    // The ordered scatter: touching entries in list order.
    for (unsigned m = touch; m; m &= m - 1) {
      const unsigned l = static_cast<unsigned>(__builtin_ctz(m));
      const std::uint32_t i = in.row[base + l], j = in.partner[base + l];
      if (i != row.grain) {
        row.flush(out);
        row = {i, 0.0, 0.0, 0.0};
      }
      row.fx += parked.fx[l];
      row.fy += parked.fy[l];
      row.torque += parked.torque_i[l];
      out.fx[j] -= parked.fx[l];
      out.fy[j] -= parked.fy[l];
      out.torque[j] += parked.torque_j[l];
    }
  }
  row.flush(out);
  alignas(64) double ratios[lanes];
  _mm512_store_pd(ratios, max_ratio);
  KernelResult result;
  for (double r : ratios) result.max_overlap = result.max_overlap < r ? r : result.max_overlap;
  result.contacts = contacts;
  return result;
}

#else

KernelResult avx512_contact_entries(const LinearSpringDashpot&, const KernelInputs&, std::uint32_t, std::uint32_t,
                                    const KernelOutputs&) {
  throw std::logic_error("avx512 kernel called on a build without it");
}

#endif

}  // namespace gouge::dem

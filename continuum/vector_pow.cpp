#include "continuum/vector_pow.hpp"

#include <cmath>

// GCC only: clang 14's calls to this vector-ABI function came back wrong (1.0 for every value)
// at -O0 and under the sanitizers, right at -O1 and up; clang builds (the sanitizer builds of
// scripts/sanitize.sh) take std::pow.
#if defined(GOUGE_LIBMVEC) && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#define GOUGE_VECTOR_POW 1
// glibc's AVX-512 exp2 and log2 (libmvec; the vector ABI's names over 8 doubles), declared with
// the target they need so that compilers for the baseline ISA pass their arguments in zmm
// registers.
extern "C" __attribute__((target("avx512f"))) __m512d _ZGVeN8v_exp2(__m512d);
extern "C" __attribute__((target("avx512f"))) __m512d _ZGVeN8v_log2(__m512d);
#endif

namespace gouge::continuum {

namespace {

void pow_scalar(const double* x, double exponent, double* out, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) out[k] = std::pow(x[k], exponent);
}

#ifdef GOUGE_VECTOR_POW
/// x^p = 2^(p log2 x), 8 values at a time. Its error is the rounding of p log2
/// x carried through exp2: about |p log2 x| x 2^-53 relative (8e-16 at I = 1e-3, 5e-15 at I = 1e-14,
/// tests/continuum/vector_pow_test.cpp), where pow is within 1 ulp; a porosity or an inertial
/// number is not known to within 1e-14 anyway. 0^p = 0 and (+inf)^p = inf for p > 0, NaN stays
/// NaN; p = 0 (0 x inf) takes std::pow.
__attribute__((target("avx512f"))) inline __m512d pow_block(__m512d x, __m512d p) {
  return _ZGVeN8v_exp2(_mm512_mul_pd(p, _ZGVeN8v_log2(x)));
}

__attribute__((target("avx512f"))) void pow_avx512(const double* x, double exponent, double* out, std::size_t n) {
  const __m512d p = _mm512_set1_pd(exponent);
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) _mm512_storeu_pd(out + k, pow_block(_mm512_loadu_pd(x + k), p));
  if (k < n) {  // the tail, masked: lanes past n read 1 and are not stored
    const __mmask8 m = static_cast<__mmask8>((1u << (n - k)) - 1u);
    _mm512_mask_storeu_pd(out + k, m, pow_block(_mm512_mask_loadu_pd(_mm512_set1_pd(1.0), m, x + k), p));
  }
}
#endif

}  // namespace

bool vector_pow_available() {
#ifdef GOUGE_VECTOR_POW
  static const bool available = __builtin_cpu_supports("avx512f");
  return available;
#else
  return false;
#endif
}

void pow_each(const double* x, double exponent, double* out, std::size_t n) {
#ifdef GOUGE_VECTOR_POW
  if (vector_pow_available() && exponent != 0.0 && std::isfinite(exponent)) return pow_avx512(x, exponent, out, n);
#endif
  pow_scalar(x, exponent, out, n);
}

}  // namespace gouge::continuum

#include "continuum/vector_pow.hpp"

#include <cmath>

// GCC only: clang 14's calls to this vector-ABI function came back wrong (1.0 for every value)
// at -O0 and under the sanitizers, right at -O1 and up; clang builds (the sanitizer builds of
// scripts/sanitize.sh) take std::pow.
#if defined(GOUGE_LIBMVEC) && defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#define GOUGE_VECTOR_POW 1
// glibc's AVX-512 pow (libmvec; the vector ABI's name for pow over 8 doubles), declared with
// the target it needs so that compilers for the baseline ISA pass its arguments in zmm registers.
extern "C" __attribute__((target("avx512f"))) __m512d _ZGVeN8vv_pow(__m512d, __m512d);
#endif

namespace gouge::continuum {

namespace {

void pow_scalar(const double* x, double exponent, double* out, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) out[k] = std::pow(x[k], exponent);
}

#ifdef GOUGE_VECTOR_POW
__attribute__((target("avx512f"))) void pow_avx512(const double* x, double exponent, double* out, std::size_t n) {
  const __m512d p = _mm512_set1_pd(exponent);
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) _mm512_storeu_pd(out + k, _ZGVeN8vv_pow(_mm512_loadu_pd(x + k), p));
  if (k < n) {  // the tail, masked: lanes past n read 1 and are not stored
    const __mmask8 m = static_cast<__mmask8>((1u << (n - k)) - 1u);
    _mm512_mask_storeu_pd(out + k, m, _ZGVeN8vv_pow(_mm512_mask_loadu_pd(_mm512_set1_pd(1.0), m, x + k), p));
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
  if (vector_pow_available()) return pow_avx512(x, exponent, out, n);
#endif
  pow_scalar(x, exponent, out, n);
}

}  // namespace gouge::continuum

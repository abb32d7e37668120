#pragma once
// x^p over an array, for the per-cell laws of a profile (Eq. 8's porosity of every cell, Eq. 5's
// inverse in a start-up's residual): 2^(p log2 x) through glibc's vector math library (libmvec,
// _ZGVeN8v_exp2 and _ZGVeN8v_log2, 8 values at a time) where the CPU has AVX-512F and the build
// is GCC's, std::pow elsewhere. The vector path is within (4 + |p log2 x|) x 2.3e-16 of std::pow
// relative (tests/continuum/vector_pow_test.cpp: the rounding of p log2 x carried through
// exp2; 8e-16 at x = 1e-3, 5e-15 at x = 1e-14), where std::pow is within 1 ulp; it costs
// 1/7.5-1/11 of std::pow per value on this project's reference CPU (`gouge bench continuum`,
// its last row).
#include <cstddef>

namespace gouge::continuum {

/// out[k] = x[k]^exponent for k < n (out may alias x).
void pow_each(const double* x, double exponent, double* out, std::size_t n);

/// True when pow_each takes the vector path on this CPU in this build.
bool vector_pow_available();

}  // namespace gouge::continuum

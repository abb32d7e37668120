#pragma once
// x^p over an array, for the per-cell laws of an output profile (Eq. 8's porosity of every
// cell): glibc's vector math library (libmvec, _ZGVeN8vv_pow, 8 values at a time) where the CPU
// has AVX-512F and the build is GCC's, std::pow elsewhere. libmvec's pow is within 1 ulp of the correctly rounded
// result, as std::pow is (both differ from each other by at most 1 ulp, 2.2e-16 relative;
// tests/continuum/vector_pow_test.cpp); it costs a third of std::pow per value on this project's
// reference CPU (`gouge bench continuum`, "+outputs").
#include <cstddef>

namespace gouge::continuum {

/// out[k] = x[k]^exponent for k < n (out may alias x).
void pow_each(const double* x, double exponent, double* out, std::size_t n);

/// True when pow_each takes the vector path on this CPU in this build.
bool vector_pow_available();

}  // namespace gouge::continuum

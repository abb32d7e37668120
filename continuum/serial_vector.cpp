#include "continuum/serial_vector.hpp"

#include <nvector/nvector_serial.h>

#include <cmath>

// Every operation in two builds, picked at load time for the CPU (GCC's target_clones): AVX2
// (x86-64-v3) and the baseline. The same operations in the same order, only wider registers,
// and no contraction into fused multiply-adds (this file is compiled with -ffp-contract=off), so
// both give the same bits. 1.18x the steady SBC solve at 1024 cells (0.52 -> 0.44 s per 20000
// solves); an AVX-512 build (x86-64-v4 beside them) was slower, 0.66 -> 0.90 s, for a reason
// not measured here (no hardware counters).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define GOUGE_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define GOUGE_CLONES
#endif

namespace gouge::continuum {

namespace {

inline double* at(N_Vector v) { return NV_DATA_S(v); }
inline long size(N_Vector v) { return static_cast<long>(NV_LENGTH_S(v)); }

/// sum over i of term(i), in four interleaved partial sums.
template <class Term>
[[gnu::always_inline]] inline double sum_of(long n, Term&& term) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  long i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += term(i);
    s1 += term(i + 1);
    s2 += term(i + 2);
    s3 += term(i + 3);
  }
  for (; i < n; ++i) s0 += term(i);
  return (s0 + s1) + (s2 + s3);
}

GOUGE_CLONES void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const double *xd = at(x), *yd = at(y);
  double* zd = at(z);
  const long n = size(x);
  if (a == 1.0 && b == 1.0) {
    for (long i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
  } else if (a == 1.0 && b == -1.0) {
    for (long i = 0; i < n; ++i) zd[i] = xd[i] - yd[i];
  } else if (a == -1.0 && b == 1.0) {
    for (long i = 0; i < n; ++i) zd[i] = yd[i] - xd[i];
  } else if (a == 1.0) {
    for (long i = 0; i < n; ++i) zd[i] = xd[i] + b * yd[i];
  } else if (b == 1.0) {
    for (long i = 0; i < n; ++i) zd[i] = a * xd[i] + yd[i];
  } else {
    for (long i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

GOUGE_CLONES void constant(double c, N_Vector z) {
  double* zd = at(z);
  for (long i = 0, n = size(z); i < n; ++i) zd[i] = c;
}

GOUGE_CLONES void product(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = at(x), *yd = at(y);
  double* zd = at(z);
  for (long i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

GOUGE_CLONES void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = at(x), *yd = at(y);
  double* zd = at(z);
  for (long i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}

GOUGE_CLONES void scale(double c, N_Vector x, N_Vector z) {
  const double* xd = at(x);
  double* zd = at(z);
  for (long i = 0, n = size(x); i < n; ++i) zd[i] = c * xd[i];
}

GOUGE_CLONES void absolute(N_Vector x, N_Vector z) {
  const double* xd = at(x);
  double* zd = at(z);
  for (long i = 0, n = size(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}

GOUGE_CLONES void inverse(N_Vector x, N_Vector z) {
  const double* xd = at(x);
  double* zd = at(z);
  for (long i = 0, n = size(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

GOUGE_CLONES void add_constant(N_Vector x, double b, N_Vector z) {
  const double* xd = at(x);
  double* zd = at(z);
  for (long i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] + b;
}

GOUGE_CLONES double dot(N_Vector x, N_Vector y) {
  const double *xd = at(x), *yd = at(y);
  return sum_of(size(x), [&](long i) { return xd[i] * yd[i]; });
}

/// The reduction of term(i) over i by pick (a binary max or min that keeps its first argument
/// unless the second wins), in four interleaved lanes started at init: the four chains run in
/// parallel, and the result is the same as one lane's, a max or min being exact.
template <class Term, class Pick>
[[gnu::always_inline]] inline double pick_of(long n, double init, Term&& term, Pick&& pick) {
  double m0 = init, m1 = init, m2 = init, m3 = init;
  long i = 0;
  for (; i + 4 <= n; i += 4) {
    m0 = pick(m0, term(i));
    m1 = pick(m1, term(i + 1));
    m2 = pick(m2, term(i + 2));
    m3 = pick(m3, term(i + 3));
  }
  for (; i < n; ++i) m0 = pick(m0, term(i));
  return pick(pick(m0, m1), pick(m2, m3));
}

// NaN entries are skipped, as nvector_serial does: a comparison with NaN is false.
[[gnu::always_inline]] inline double larger(double m, double a) { return a > m ? a : m; }
[[gnu::always_inline]] inline double smaller(double m, double a) { return a < m ? a : m; }

GOUGE_CLONES double max_norm(N_Vector x) {
  const double* xd = at(x);
  return pick_of(
      size(x), 0.0, [&](long i) { return std::abs(xd[i]); }, larger);
}

GOUGE_CLONES double weighted_square_sum(N_Vector x, N_Vector w) {
  const double *xd = at(x), *wd = at(w);
  return sum_of(size(x), [&](long i) {
    const double p = xd[i] * wd[i];
    return p * p;
  });
}

GOUGE_CLONES double weighted_square_sum_masked(N_Vector x, N_Vector w, N_Vector id) {
  const double *xd = at(x), *wd = at(w), *idd = at(id);
  return sum_of(size(x), [&](long i) {
    const double p = idd[i] > 0.0 ? xd[i] * wd[i] : 0.0;
    return p * p;
  });
}

double wrms_norm(N_Vector x, N_Vector w) { return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(size(x))); }

double wrms_norm_masked(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(weighted_square_sum_masked(x, w, id) / static_cast<double>(size(x)));
}

GOUGE_CLONES double minimum(N_Vector x) {
  const double* xd = at(x);
  return pick_of(
      size(x), xd[0], [&](long i) { return xd[i]; }, smaller);
}

double weighted_l2_norm(N_Vector x, N_Vector w) { return std::sqrt(weighted_square_sum(x, w)); }

GOUGE_CLONES double l1_norm(N_Vector x) {
  const double* xd = at(x);
  return sum_of(size(x), [&](long i) { return std::abs(xd[i]); });
}

GOUGE_CLONES void compare(double c, N_Vector x, N_Vector z) {
  const double* xd = at(x);
  double* zd = at(z);
  for (long i = 0, n = size(x); i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

GOUGE_CLONES sunbooleantype inverse_test(N_Vector x, N_Vector z) {
  const double* xd = at(x);
  double* zd = at(z);
  bool no_zero = true;
  for (long i = 0, n = size(x); i < n; ++i) {
    if (xd[i] == 0.0)
      no_zero = false;
    else
      zd[i] = 1.0 / xd[i];
  }
  return no_zero ? SUNTRUE : SUNFALSE;
}

/// The constraint test of nvector_serial: c = +-2 requires x * c > 0, c = +-1 requires
/// x * c >= 0; m marks the violations. True when there are none.
GOUGE_CLONES sunbooleantype constraint_mask(N_Vector c, N_Vector x, N_Vector m) {
  const double *cd = at(c), *xd = at(x);
  double* md = at(m);
  const long n = size(x);
  for (long i = 0; i < n; ++i) {  // branch-free: the compiler vectorises it
    const double a = std::abs(cd[i]), p = xd[i] * cd[i];
    // c = 0 gives a = 0: neither test holds.
    const bool bad = ((a > 1.5) & (p <= 0.0)) | ((a > 0.5) & (p < 0.0));
    md[i] = bad ? 1.0 : 0.0;
  }
  return pick_of(
             n, 0.0, [&](long i) { return md[i]; }, larger) > 0.0
             ? SUNFALSE
             : SUNTRUE;
}

GOUGE_CLONES double min_quotient(N_Vector num, N_Vector denom) {
  const double *nd = at(num), *dd = at(denom);
  bool none = true;
  double m = BIG_REAL;
  for (long i = 0, n = size(num); i < n; ++i) {
    if (dd[i] == 0.0) continue;
    const double q = nd[i] / dd[i];
    m = none || q < m ? q : m;
    none = false;
  }
  return m;
}

GOUGE_CLONES int linear_combination(int count, double* c, N_Vector* x, N_Vector z) {
  double* zd = at(z);
  const long n = size(z);
  // z may be x[0] (z = c0 z + ...): the first term is written first, the rest added.
  const double* x0 = at(x[0]);
  for (long i = 0; i < n; ++i) zd[i] = c[0] * x0[i];
  for (int k = 1; k < count; ++k) {
    const double* xk = at(x[k]);
    const double ck = c[k];
    for (long i = 0; i < n; ++i) zd[i] += ck * xk[i];
  }
  return 0;
}

GOUGE_CLONES int scale_add_multi(int count, double* a, N_Vector x, N_Vector* y, N_Vector* z) {
  const double* xd = at(x);
  const long n = size(x);
  for (int k = 0; k < count; ++k) {
    const double* yd = at(y[k]);
    double* zd = at(z[k]);
    const double ak = a[k];
    for (long i = 0; i < n; ++i) zd[i] = ak * xd[i] + yd[i];
  }
  return 0;
}

int dot_multi(int count, N_Vector x, N_Vector* y, double* dots) {
  for (int k = 0; k < count; ++k) dots[k] = dot(x, y[k]);
  return 0;
}

}  // namespace

void install_serial_operations(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = quotient;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvdotprod = dot;
  ops->nvmaxnorm = max_norm;
  ops->nvwrmsnormmask = wrms_norm_masked;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvmin = minimum;
  ops->nvwl2norm = weighted_l2_norm;
  ops->nvl1norm = l1_norm;
  ops->nvcompare = compare;
  ops->nvinvtest = inverse_test;
  ops->nvconstrmask = constraint_mask;
  ops->nvminquotient = min_quotient;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
  ops->nvdotprodmulti = dot_multi;
  ops->nvdotprodlocal = dot;
  ops->nvmaxnormlocal = max_norm;
  ops->nvminlocal = minimum;
  ops->nvl1normlocal = l1_norm;
  ops->nvinvtestlocal = inverse_test;
  ops->nvconstrmasklocal = constraint_mask;
  ops->nvminquotientlocal = min_quotient;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvwsqrsummasklocal = weighted_square_sum_masked;
}

N_Vector new_serial_vector(long length, SUNContext ctx) {
  N_Vector v = N_VNew_Serial(length, ctx);
  if (v) install_serial_operations(v);
  return v;
}

}  // namespace gouge::continuum

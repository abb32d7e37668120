#pragma once
// Forward-mode dual numbers: a value and its derivatives along K seed directions. The
// residuals of the steady and transient solvers are written once, as templates on the scalar
// type; evaluated on Dual<K> with the K unknowns of a cell's stencil seeded, they give that
// cell's rows of the exact Jacobian (no step size, no cancellation).
//
// One choice differs from calculus: pow(x, p) at x = 0 with p < 1 (Eq. 5's I^b at rest) has
// an infinite slope; it is given slope 0 here (the one-sided limit Newton can use), and the
// residuals keep their state away from that kink where it matters (g_floor, rate_floor).
#include <array>
#include <cmath>

namespace gouge::continuum {

template <int K>
struct Dual {
  double v = 0.0;
  std::array<double, K> d{};

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants convert implicitly, as doubles do
  static Dual seed(double value, int direction, double slope = 1.0) {
    Dual x(value);
    x.d[direction] = slope;
    return x;
  }

  Dual& operator+=(const Dual& o) {
    v += o.v;
    for (int k = 0; k < K; ++k) d[k] += o.d[k];
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    v -= o.v;
    for (int k = 0; k < K; ++k) d[k] -= o.d[k];
    return *this;
  }
  Dual& operator*=(const Dual& o) {
    for (int k = 0; k < K; ++k) d[k] = d[k] * o.v + v * o.d[k];
    v *= o.v;
    return *this;
  }
  Dual& operator/=(const Dual& o) {
    const double inv = 1.0 / o.v;
    for (int k = 0; k < K; ++k) d[k] = (d[k] - v * inv * o.d[k]) * inv;
    v *= inv;
    return *this;
  }
};

/// The value of a scalar, double or dual.
inline double value(double x) { return x; }
template <int K>
double value(const Dual<K>& x) {
  return x.v;
}

template <int K>
Dual<K> operator-(Dual<K> a) {
  a.v = -a.v;
  for (auto& x : a.d) x = -x;
  return a;
}
template <int K>
Dual<K> operator+(Dual<K> a, const Dual<K>& b) {
  return a += b;
}
template <int K>
Dual<K> operator-(Dual<K> a, const Dual<K>& b) {
  return a -= b;
}
template <int K>
Dual<K> operator*(Dual<K> a, const Dual<K>& b) {
  return a *= b;
}
template <int K>
Dual<K> operator/(Dual<K> a, const Dual<K>& b) {
  return a /= b;
}
template <int K>
Dual<K> operator+(Dual<K> a, double b) {
  a.v += b;
  return a;
}
template <int K>
Dual<K> operator+(double b, Dual<K> a) {
  a.v += b;
  return a;
}
template <int K>
Dual<K> operator-(Dual<K> a, double b) {
  a.v -= b;
  return a;
}
template <int K>
Dual<K> operator-(double b, const Dual<K>& a) {
  return -a + b;
}
template <int K>
Dual<K> operator*(Dual<K> a, double b) {
  a.v *= b;
  for (auto& x : a.d) x *= b;
  return a;
}
template <int K>
Dual<K> operator*(double b, Dual<K> a) {
  return a * b;
}
template <int K>
Dual<K> operator/(Dual<K> a, double b) {
  return a * (1.0 / b);
}
template <int K>
Dual<K> operator/(double b, const Dual<K>& a) {
  return Dual<K>(b) / a;
}

#define GOUGE_DUAL_COMPARE(op)                           \
  template <int K>                                       \
  bool operator op(const Dual<K>& a, const Dual<K>& b) { \
    return a.v op b.v;                                   \
  }                                                      \
  template <int K>                                       \
  bool operator op(const Dual<K>& a, double b) {         \
    return a.v op b;                                     \
  }                                                      \
  template <int K>                                       \
  bool operator op(double a, const Dual<K>& b) {         \
    return a op b.v;                                     \
  }
GOUGE_DUAL_COMPARE(<)
GOUGE_DUAL_COMPARE(<=)
GOUGE_DUAL_COMPARE(>)
GOUGE_DUAL_COMPARE(>=)
#undef GOUGE_DUAL_COMPARE

/// f(x) with f(x.v) = value and f'(x.v) = slope.
template <int K>
Dual<K> chain(const Dual<K>& x, double value, double slope) {
  Dual<K> out(value);
  for (int k = 0; k < K; ++k) out.d[k] = slope * x.d[k];
  return out;
}

template <int K>
Dual<K> pow(const Dual<K>& x, double p) {
  const double value = std::pow(x.v, p);
  const double slope = x.v != 0.0 ? p * value / x.v : (p == 1.0 ? 1.0 : 0.0);
  return chain(x, value, slope);
}
template <int K>
Dual<K> sqrt(const Dual<K>& x) {
  const double value = std::sqrt(x.v);
  return chain(x, value, value > 0.0 ? 0.5 / value : 0.0);
}
template <int K>
Dual<K> exp(const Dual<K>& x) {
  const double value = std::exp(x.v);
  return chain(x, value, value);
}
template <int K>
Dual<K> abs(const Dual<K>& x) {
  return x.v < 0.0 ? -x : x;
}
template <int K>
Dual<K> cosh(const Dual<K>& x) {
  return chain(x, std::cosh(x.v), std::sinh(x.v));
}
template <int K>
Dual<K> tanh(const Dual<K>& x) {
  const double t = std::tanh(x.v);
  return chain(x, t, 1.0 - t * t);
}
template <int K>
const Dual<K>& max(const Dual<K>& a, const Dual<K>& b) {
  return a.v < b.v ? b : a;
}

}  // namespace gouge::continuum

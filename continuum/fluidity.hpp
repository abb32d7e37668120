#pragma once
// Nonlocal granular fluidity (Kamrin & Koval, PRL 108, 178301, 2012; Henann & Kamrin, PNAS
// 2013 and Int. J. Plasticity 2014), in gouge's units (common/units.hpp).
//
//   gammadot = g mu                                       (fluidity: g = gammadot / mu)
//   local law: mu_loc(I), I = gammadot d / sqrt(P / rho)  (Eq. 3 with the local shear rate)
//   g_loc(mu, P) = sqrt(P / (rho d^2)) I_loc(mu) / mu     (I_loc the inverse of mu_loc; 0 below mu_s)
//   steady:  A^2 d^2 g'' = S(g)  with
//     kamrin_koval   S = |mu - mu_s|^(2 alpha) (g - g_loc)   (xi = A d / |mu - mu_s|^alpha)
//     henann_kamrin  S = (mu_loc(I(mu g)) - mu) g           (any local law, also non-monotonic)
//   dynamic: t_g dg/dt = A^2 d^2 g'' - S(g)
// The henann_kamrin form linearised about g = 0 gives t_g dg/dt = A^2 d^2 g'' + (mu - mu_s) g:
// between g = 0 walls, perturbations grow iff mu - mu_s > (pi A d / H)^2.
#include <cmath>

#include "common/units.hpp"
#include "continuum/laws.hpp"
#include "continuum/model_spec.hpp"

namespace gouge::continuum {

/// The local friction law a model uses: Eq. 5, plus for the localizing model the dilatancy
/// barrier  mu_loc(I) = mu(I) + B max(0, 1 - (phi(I) - phi_qs) / (phi_c - phi_qs))  (Eqs. 8, 12):
/// material below the critical porosity must spend extra work to dilate before it shears.
struct LocalLaw {
  FrictionLaw friction;
  DilatancyLaw dilatancy;
  double barrier = 0.0;  ///< B (0: plain Eq. 5)
  double critical_porosity_excess = 3.2e-3;
  double sbc_shift = 0.0;  ///< c_N of Eq. 6 when g_loc inverts Eq. 6 (0: Eq. 5)
  double sbc_exponent = 0.3;

  double yield() const { return friction.mu_qs + barrier; }  ///< mu_loc(0)
};

LocalLaw local_law(const Laws& laws, const ModelSpec& model);

/// mu_loc(I).
template <class T>
Real<T> local_friction(const LocalLaw& law, const T& inertial_number) {
  Real<T> mu = friction(law.friction, inertial_number);
  if (law.barrier > 0.0) {
    const Real<T> excess = porosity(law.dilatancy, inertial_number) - law.dilatancy.phi_qs;
    const Real<T> deficit = 1.0 - excess / law.critical_porosity_excess;
    if (deficit > 0.0) mu += law.barrier * deficit;
  }
  return mu;
}

/// Inertial number of a shear rate under pressure P (d = 1).
template <class T>
Real<T> inertial_number_of(const T& shear_rate, double pressure) {
  using std::abs;
  return abs(Real<T>(shear_rate)) / std::sqrt(pressure / units::grain_density);
}

/// g_loc(mu, P) given Eq. 5's inverse at mu (inertial_number_for(law.friction, mu), computed by
/// the caller, e.g. 8 cells at a time): times Eq. 6's shift (1 + c_N P^k / (mu - mu_qs)) when the
/// law carries one; 0 at or below mu_qs.
template <class T>
Real<T> local_fluidity_given(const LocalLaw& law, const T& mu, Real<T> inertial, double pressure) {
  const FrictionLaw& f = law.friction;
  if (!(mu > f.mu_qs)) return Real<T>(0.0);
  if (law.sbc_shift > 0)
    inertial *= 1.0 + law.sbc_shift * std::pow(pressure, law.sbc_exponent) / (Real<T>(mu) - f.mu_qs);
  return std::sqrt(pressure / units::grain_density) * inertial / Real<T>(mu);
}

/// g_loc(mu, P) for the monotonic law: Eq. 5's inverse, times Eq. 6's shift
/// (1 + c_N P^k / (mu - mu_qs)) when the law carries one; 0 at or below mu_qs.
template <class T>
Real<T> local_fluidity(const LocalLaw& law, const T& mu, double pressure) {
  if (!(mu > law.friction.mu_qs)) return Real<T>(0.0);
  return local_fluidity_given(law, mu, inertial_number_for(law.friction, mu), pressure);
}

/// Cooperativity coefficient |mu - mu_s|^(2 alpha) of the Kamrin-Koval form.
template <class T>
Real<T> cooperativity(const T& mu, double mu_s, double alpha) {
  using std::abs;
  using std::pow;
  const Real<T> distance = abs(Real<T>(mu) - mu_s);
  if (alpha == 0.5) return distance;
  return pow(distance, 2.0 * alpha);
}

/// Decay length xi = A d / |mu - mu_s|^alpha (d = 1).
inline double cooperativity_length(double amplitude, double mu, double mu_s, double alpha) {
  return amplitude / std::pow(std::abs(mu - mu_s), alpha);
}

/// S(g) of the Kamrin-Koval form given g_loc at mu.
template <class T>
Real<T> kamrin_koval_source(const LocalLaw& law, double alpha, const T& g, const T& mu, const Real<T>& g_loc) {
  return cooperativity(mu, law.friction.mu_qs, alpha) * (g - g_loc);
}

/// S(g) of the chosen form at friction mu (>= 0) and pressure P.
template <class T>
Real<T> fluidity_source(FluidityForm form, const LocalLaw& law, double alpha, const T& g, const T& mu,
                        double pressure) {
  if (form == FluidityForm::kamrin_koval)
    return kamrin_koval_source(law, alpha, g, mu, local_fluidity(law, mu, pressure));
  const Real<T> inertial = inertial_number_of(mu * g, pressure);
  return (local_friction(law, inertial) - mu) * g;
}

}  // namespace gouge::continuum

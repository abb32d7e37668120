#pragma once
// The local constitutive laws of the paper, as pure functions with their parameters.
//   Eq. 5  friction law       mu(I)  = mu_qs + a_mu I^b_mu
//   Eq. 6  SBC friction law   I = mu^-1(mu) [1 + c_N N^0.3 / (mu - mu_qs)]
//   Eq. 8  dilatancy law      phi(I) = phi_qs + a_phi I^b_phi
//   Eq. 11 critical inertial number I_c = phi^-1(phi_c), phi_c = phi_qs + (phi_c - phi_qs) (Eq. 12)
// Units: non-dimensional (common/units.hpp). Solvers take these structs as parameters.
#include <cmath>
#include <type_traits>
#include <vector>

namespace gouge::continuum {

/// The result type of a law evaluated at T: double for any arithmetic argument, else T (the
/// dual numbers of continuum/dual.hpp, for exact Jacobians). The laws are templates so that
/// the solvers differentiate the very functions they solve with.
template <class T>
using Real = std::conditional_t<std::is_arithmetic_v<T>, double, T>;

/// Eq. 5 with the paper's fit (95% CI: 0.258 +- 0.002, 0.85 +- 0.05, 0.81 +- 0.04).
struct FrictionLaw {
  double mu_qs = 0.258;
  double a = 0.85;
  double b = 0.81;
};

/// Eq. 8 with the paper's fit (0.1858 +- 0.0004, 0.224 +- 0.004, 0.85 +- 0.02).
struct DilatancyLaw {
  double phi_qs = 0.1858;
  double a = 0.224;
  double b = 0.85;
};

/// All laws of a scene's [laws] table.
struct Laws {
  FrictionLaw friction;
  DilatancyLaw dilatancy;
  double c_N = 0.17;                         ///< Eq. 6 (0.17 +- 0.03)
  double sbc_exponent = 0.3;                 ///< Eq. 6's N exponent
  double critical_porosity_excess = 3.2e-3;  ///< phi_c - phi_qs, Eq. 12
};

/// Eq. 5.
template <class T>
Real<T> friction(const FrictionLaw& law, const T& inertial_number) {
  using std::pow;
  return law.mu_qs + law.a * pow(Real<T>(inertial_number), law.b);
}
/// d mu / d I of Eq. 5.
inline double friction_slope(const FrictionLaw& law, double inertial_number) {
  return law.a * law.b * std::pow(inertial_number, law.b - 1.0);
}
/// Inverse of Eq. 5: I for mu; 0 at or below mu_qs.
template <class T>
Real<T> inertial_number_for(const FrictionLaw& law, const T& mu) {
  using std::pow;
  if (!(mu > law.mu_qs)) return Real<T>(0.0);
  return pow((Real<T>(mu) - law.mu_qs) / law.a, 1.0 / law.b);
}

/// Eq. 6: inertial number under SBC at friction mu and normal stress N; 0 at or below mu_qs.
inline double sbc_inertial_number(const Laws& laws, double mu, double normal_stress) {
  if (mu <= laws.friction.mu_qs) return 0.0;
  return inertial_number_for(laws.friction, mu) *
         (1.0 + laws.c_N * std::pow(normal_stress, laws.sbc_exponent) / (mu - laws.friction.mu_qs));
}

/// Eq. 8.
template <class T>
Real<T> porosity(const DilatancyLaw& law, const T& inertial_number) {
  using std::pow;
  return law.phi_qs + law.a * pow(Real<T>(inertial_number), law.b);
}
/// Eq. 8 of every value of `inertial`, in place (the porosity profile of a solution; the
/// powers 8 at a time where the CPU allows, continuum/vector_pow.hpp).
void porosity_profile(const DilatancyLaw& law, std::vector<double>& inertial);
/// Inverse of Eq. 8; 0 at or below phi_qs.
inline double inertial_number_for_porosity(const DilatancyLaw& law, double phi) {
  return phi > law.phi_qs ? std::pow((phi - law.phi_qs) / law.a, 1.0 / law.b) : 0.0;
}

/// Eq. 11 with Eq. 12: I_c = phi^-1(phi_qs + excess). With the paper's values 6.75e-3
/// (the paper quotes 6e-3, rounded from its own data).
inline double critical_inertial_number(const Laws& laws) {
  return inertial_number_for_porosity(laws.dilatancy, laws.dilatancy.phi_qs + laws.critical_porosity_excess);
}

/// Barker & Gray (JFM 2017; Barker et al. JFM 2015) well-posedness of incompressible mu(I):
///   C(I) = 4 nu^2 - 4 nu + mu^2 (1 - nu/2)^2,  nu = I mu'(I) / mu,
/// ill-posed where C > 0. For Eq. 5 with the paper's fit that is I < 2.05e-3 (and very large I).
inline double well_posedness(const FrictionLaw& law, double inertial_number) {
  const double mu = friction(law, inertial_number);
  const double nu = inertial_number * friction_slope(law, inertial_number) / mu;
  return 4.0 * nu * nu - 4.0 * nu + mu * mu * (1.0 - 0.5 * nu) * (1.0 - 0.5 * nu);
}

}  // namespace gouge::continuum

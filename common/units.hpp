#pragma once
// The unit system of gouge, stated once (paper Sect. 3, Table 1).
//
// Every quantity in gouge is non-dimensional. The scales are
//   length  d      the mean grain diameter,
//   mass    m      the mass of the mean-size grain,
//   force   kn*d   the normal contact stiffness times d,
// so time is measured in t0 = sqrt(m/kn), velocity in d/t0, 2D stress in kn (force per length),
// and the normal stress N equals the inverse contact-stiffness number 1/kappa (Eq. 4).
// In 2D the grain density is rho = m / (pi d^2 / 4) = 4/pi, so the mean grain has m = 1.
// Conversion to SI happens only at the edge (`gouge units`), with the paper's quartz example.
#include <cmath>

namespace gouge::units {

inline constexpr double pi = 3.14159265358979323846;
/// 2D grain mass density in m/d^2: the mean grain (d = 1) has unit mass.
inline constexpr double grain_density = 4.0 / pi;

/// Mass of a disk of the given diameter (in d), in m.
inline double disk_mass(double diameter) { return grain_density * pi * 0.25 * diameter * diameter; }

/// Inertial number, Eq. 3: I = V d / (H sqrt(N / rho)).
inline double inertial_number(double wall_velocity, double thickness, double normal_stress) {
  return wall_velocity / (thickness * std::sqrt(normal_stress / grain_density));
}

/// Wall velocity that gives inertial number I in a layer of thickness H under N (inverse of Eq. 3).
inline double wall_velocity_for(double inertial_number, double thickness, double normal_stress) {
  return inertial_number * thickness * std::sqrt(normal_stress / grain_density);
}

/// The paper's illustrative SI scales for quartz (Sect. 3): d = 1 mm, E = kn/d = 6e10 Pa,
/// rho = 2640 kg/m^3 (3D density of the mean grain, m = rho pi d^3 / 6).
struct SiScales {
  double diameter_m = 1e-3;
  double youngs_modulus_pa = 6e10;
  double density_kg_m3 = 2640.0;
  double mass_kg() const { return density_kg_m3 * pi * diameter_m * diameter_m * diameter_m / 6.0; }
  double stiffness_n_m() const { return youngs_modulus_pa * diameter_m; }
  double time_s() const { return std::sqrt(mass_kg() / stiffness_n_m()); }
  double velocity_m_s() const { return diameter_m / time_s(); }
  double stress_pa() const { return youngs_modulus_pa; }
};

}  // namespace gouge::units

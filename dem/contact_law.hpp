#pragma once
// Linear spring-dashpot contact with Coulomb friction: the paper's Eqs. 1-2.
//
// Units: gouge's non-dimensional units (common/units.hpp): lengths in d, masses in m, forces in kn*d.
//
// Normal force (Eq. 1), as a magnitude along the contact normal, repulsive positive:
//     F_n = kn * delta - gamma_n * m_eff * v_n,
// where delta is the overlap and v_n = (v_j - v_i) . n is the normal relative velocity (negative
// on approach), n points from grain i to grain j and m_eff = m_i m_j / (m_i + m_j).
// Choice (documented in docs/physics.md): by default the force is clamped at zero so that the
// dashpot never makes a separating contact attractive (`allow_attraction = false`). With
// `allow_attraction = true` Eq. 1 is used as written.
//
// Tangential force (Eq. 2), along t = (-n_y, n_x):
//     F_t = kt * lambda + gamma_t * m_eff * v_t,   |F_t| <= mu_g * F_n,
// lambda = integral of v_t since the contact formed, v_t the tangential velocity of grain j's
// contact point relative to grain i's. Sign choice: the paper writes Eq. 2 with -kt lambda and
// +(R_i w_i + R_j w_j) x n; taken literally these give a spring that pushes along the slip and
// a rolling term of the wrong sign. gouge uses the contact-point kinematics
//     v_t = (v_j - v_i) . t - (a_i w_i + a_j w_j),
// with lever arms a = R - delta/2 to the middle of the overlap (they add up to the centre
// distance, so contact torques conserve angular momentum exactly; R is recovered as delta -> 0),
// and a force on i that opposes the slip of i relative to j. When the Coulomb cap is reached
// the spring is reset as LAMMPS' gran/hooke/history does: spring and dashpot together equal the
// capped force, kt * lambda + gamma_t m_eff v_t = +-mu_g F_n (with the paper's gamma_t = 0 this
// is kt * lambda = +-mu_g F_n).
#include <cmath>

namespace gouge::dem {

/// Contact parameters (Table 1 defaults).
struct LinearSpringDashpot {
  double kn = 1.0;                ///< normal stiffness, kn
  double kt = 0.5;                ///< tangential stiffness, kn
  double gamma_n = 0.5;           ///< normal damping rate, 1/t0 (multiplies m_eff)
  double gamma_t = 0.0;           ///< tangential damping rate, 1/t0
  double mu_g = 0.5;              ///< grain surface friction coefficient
  bool allow_attraction = false;  ///< Eq. 1 as written (dashpot may pull during separation)
};

/// Effective mass from inverse masses (an inverse mass of 0 stands for a fixed wall).
inline double effective_mass(double inv_mass_i, double inv_mass_j) { return 1.0 / (inv_mass_i + inv_mass_j); }

/// Eq. 1: normal force magnitude (repulsive positive) for an overlap and normal relative speed.
inline double normal_force(const LinearSpringDashpot& law, double overlap, double normal_speed, double m_eff) {
  const double force = law.kn * overlap - law.gamma_n * m_eff * normal_speed;
  return law.allow_attraction ? force : (force > 0.0 ? force : 0.0);
}

struct TangentialContact {
  double force;         ///< F_t along t on grain i
  double displacement;  ///< updated lambda
  bool sliding;         ///< the Coulomb cap was reached
};

/// Eq. 2 with the Coulomb cap: advance lambda by v_t dt and return the capped force.
inline TangentialContact tangential_force(const LinearSpringDashpot& law, double displacement, double tangential_speed,
                                          double dt, double normal_force_magnitude, double m_eff) {
  const double lambda = displacement + tangential_speed * dt;
  const double trial = law.kt * lambda + law.gamma_t * m_eff * tangential_speed;
  const double cap = law.mu_g * (normal_force_magnitude > 0.0 ? normal_force_magnitude : 0.0);
  if (std::abs(trial) <= cap) return {trial, lambda, false};
  const double capped = std::copysign(cap, trial);
  const double damping = law.gamma_t * m_eff * tangential_speed;
  return {capped, law.kt > 0.0 ? (capped - damping) / law.kt : 0.0, true};
}

/// Natural frequency, damping rate and duration of a two-body contact of reduced mass m_eff
/// under Eq. 1 without clamping: delta'' + gamma_n delta' + (kn/m_eff) delta = 0.
double contact_angular_frequency(const LinearSpringDashpot& law, double m_eff);
/// Time from first touch until the overlap returns to zero (pi / omega).
double collision_time(const LinearSpringDashpot& law, double m_eff);
/// Normal coefficient of restitution of a head-on collision, analytic.
/// Eq. 1 as written: e = exp(-beta pi / omega), beta = gamma_n / 2.
/// With clamping, the contact ends when F_n reaches zero, before the overlap does; the
/// relative speed at that instant gives e (also closed form).
double restitution(const LinearSpringDashpot& law, double m_eff);

/// The physical parameterisation: kn and gamma_n that give restitution e and collision time
/// t_c (Eq. 1 as written, no clamping) for reduced mass m_eff; other fields from `base`.
/// Throws std::invalid_argument when e is outside (0, 1] or t_c or m_eff is not positive.
LinearSpringDashpot from_restitution(double e, double contact_time, double m_eff, LinearSpringDashpot base = {});

/// Largest stable velocity-Verlet step for contacts between grains of the given smallest
/// mass: 2 / omega_max over the normal mode (m_eff = m_min / 2, and m_min against a fixed
/// wall) and the tangential-rotational mode of disks (effective mass m_eff / 3).
double stable_time_step(const LinearSpringDashpot& law, double smallest_mass);

/// The default step: 0.1 x the time sqrt(m_min / kn) for an elastic wave to cross the smallest
/// grain (paper Sect. 2; dt = 0.08 for d_min = 0.8 with Table 1 values).
double default_time_step(const LinearSpringDashpot& law, double smallest_mass);

}  // namespace gouge::dem

namespace gouge::dem {
/// gamma_n that gives head-on restitution e for reduced mass m_eff at stiffness kn (kn is the
/// force unit, so it stays fixed); Eq. 1 as written, or with the non-attractive clamp
/// (solved numerically). Throws std::invalid_argument for e outside (0, 1].
double gamma_n_for_restitution(double e, double kn, double m_eff, bool allow_attraction);
}  // namespace gouge::dem

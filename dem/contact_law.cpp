#include "dem/contact_law.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gouge::dem {

double contact_angular_frequency(const LinearSpringDashpot& law, double m_eff) {
  const double omega0_sq = law.kn / m_eff;
  const double beta = 0.5 * law.gamma_n;
  const double omega_sq = omega0_sq - beta * beta;
  if (omega_sq <= 0.0)
    throw std::invalid_argument("grains.gamma_n: overdamped contact, need gamma_n < 2 sqrt(kn/m_eff)");
  return std::sqrt(omega_sq);
}

double collision_time(const LinearSpringDashpot& law, double m_eff) {
  return 3.14159265358979323846 / contact_angular_frequency(law, m_eff);
}

double restitution(const LinearSpringDashpot& law, double m_eff) {
  const double pi = 3.14159265358979323846;
  const double omega = contact_angular_frequency(law, m_eff);
  const double beta = 0.5 * law.gamma_n;
  if (law.allow_attraction || beta == 0.0) return std::exp(-beta * pi / omega);
  // delta(t) = (v0/omega) e^{-beta t} sin(omega t); F_n = m_eff (omega0^2 delta + 2 beta delta').
  // F_n = 0 where tan(omega t) = -2 beta omega / (omega0^2 - 2 beta^2), in (pi/2, pi) or (0, pi/2).
  const double omega0_sq = law.kn / m_eff;
  double phase = std::atan2(-2.0 * beta * omega, omega0_sq - 2.0 * beta * beta);
  if (phase <= 0.0) phase += pi;
  const double t = phase / omega;
  const double speed = std::exp(-beta * t) * (std::cos(omega * t) - beta / omega * std::sin(omega * t));
  return -speed;
}

LinearSpringDashpot from_restitution(double e, double contact_time, double m_eff, LinearSpringDashpot base) {
  if (!(e > 0.0 && e <= 1.0))
    throw std::invalid_argument("grains.restitution = " + std::to_string(e) + ": allowed range (0, 1]");
  if (!(contact_time > 0.0))
    throw std::invalid_argument("grains.contact_time = " + std::to_string(contact_time) + ": must be > 0");
  if (!(m_eff > 0.0)) throw std::invalid_argument("reduced mass = " + std::to_string(m_eff) + ": must be > 0");
  const double pi = 3.14159265358979323846;
  const double omega = pi / contact_time;
  const double beta = -std::log(e) / contact_time;
  base.kn = m_eff * (omega * omega + beta * beta);
  base.gamma_n = 2.0 * beta;
  base.allow_attraction = true;
  return base;
}

double stable_time_step(const LinearSpringDashpot& law, double smallest_mass) {
  // Against a fixed wall grain the reduced mass is the grain's own mass; between two small
  // grains it is half of it: the latter is the stiffest mode.
  const double m_eff = 0.5 * smallest_mass;
  const double omega_normal = std::sqrt(law.kn / m_eff);
  // A disk (I = m R^2 / 2) has tangential contact-point mobility 3/m: effective mass m_eff/3.
  const double omega_tangential = std::sqrt(3.0 * law.kt / m_eff);
  const double omega_max = std::max(omega_normal, omega_tangential);
  // Damping narrows the bound of velocity Verlet slightly: 2/omega (sqrt(1+z^2) - z), z = gamma/(2 omega).
  const double z = 0.5 * std::max(law.gamma_n, law.gamma_t) / omega_max;
  return 2.0 / omega_max * (std::sqrt(1.0 + z * z) - z);
}

double default_time_step(const LinearSpringDashpot& law, double smallest_mass) {
  return 0.1 * std::sqrt(smallest_mass / law.kn);
}

}  // namespace gouge::dem

namespace gouge::dem {
double gamma_n_for_restitution(double e, double kn, double m_eff, bool allow_attraction) {
  if (!(e > 0.0 && e <= 1.0))
    throw std::invalid_argument("grains.restitution = " + std::to_string(e) + ": allowed range (0, 1]");
  if (e == 1.0) return 0.0;
  LinearSpringDashpot law;
  law.kn = kn;
  law.allow_attraction = allow_attraction;
  // restitution() decreases monotonically with gamma_n: bisect up to near critical damping.
  double lo = 0.0, hi = 2.0 * std::sqrt(kn / m_eff) * 0.999;
  for (int k = 0; k < 200; ++k) {
    law.gamma_n = 0.5 * (lo + hi);
    (restitution(law, m_eff) > e ? lo : hi) = law.gamma_n;
  }
  return 0.5 * (lo + hi);
}
}  // namespace gouge::dem

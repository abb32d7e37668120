#include "continuum/laws.hpp"

#include "continuum/vector_pow.hpp"

namespace gouge::continuum {

void porosity_profile(const DilatancyLaw& law, std::vector<double>& inertial) {
  pow_each(inertial.data(), law.b, inertial.data(), inertial.size());
  for (double& v : inertial) v = law.phi_qs + law.a * v;  // Eq. 8
}

}  // namespace gouge::continuum

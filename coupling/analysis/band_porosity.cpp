#include "coupling/analysis/band_porosity.hpp"

#include <cmath>

namespace gouge::fit {

namespace {

/// Eq. 11: I_c = phi^-1(phi_qs + excess); 0 where the excess is not positive.
double critical_inertial(const continuum::DilatancyLaw& law, double excess) {
  return excess > 0 ? continuum::inertial_number_for_porosity(law, law.phi_qs + excess) : 0.0;
}

}  // namespace

BandPorosity band_porosity(const std::vector<double>& inertial, const std::vector<double>& inside,
                           const std::vector<double>& outside, const std::vector<double>& banded_fraction, double limit,
                           const continuum::DilatancyLaw& law) {
  std::vector<double> below, above, unbanded;
  for (std::size_t k = 0; k < inertial.size(); ++k) {
    (inertial[k] < limit ? below : above).push_back(inside[k] - outside[k]);
    if (k < banded_fraction.size() && banded_fraction[k] == 0.0) unbanded.push_back(inside[k] - outside[k]);
  }
  BandPorosity r;
  r.runs_below = below.size();
  r.runs_above = above.size();
  const MeanError b = mean_with_error(below), a = mean_with_error(above);
  r.excess = b.mean, r.excess_err = b.error;
  r.control = a.mean, r.control_err = a.error;
  const MeanError u = mean_with_error(unbanded);
  r.runs_without_bands = unbanded.size();
  r.unbanded = u.mean, r.unbanded_err = u.error;
  if (!below.empty()) {
    r.critical_inertial_number = critical_inertial(law, r.excess);
    r.critical_inertial_ci = {critical_inertial(law, r.excess - 1.96 * r.excess_err),
                              critical_inertial(law, r.excess + 1.96 * r.excess_err)};
  }
  const double combined = std::hypot(r.excess_err, r.control_err);
  r.band_signature = !below.empty() && !above.empty() && r.excess - r.control > 2.0 * combined && combined > 0;
  return r;
}

}  // namespace gouge::fit

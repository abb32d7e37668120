#pragma once
// Porosity inside and outside fast zones across DEM runs (paper Sect. 6, Fig. 9b). The paper
// takes phi_c - phi_qs as the mean inside-minus-outside difference over quasistatic runs (I below
// a limit; it uses I < 1e-3) and I_c from Eq. 11 with the dilatancy law (Eq. 8). The same
// difference over the runs above the limit is the control: where it is as large, the difference
// is no band signature (fast zones are looser in any flow), and the I_c read from it is moot.
// A second control: the same difference over the runs in which no frame is banded (the band
// analysis of localization.hpp); the paper's mechanism needs it to be smaller than the banded
// runs' difference.
#include <cstddef>
#include <vector>

#include "continuum/laws.hpp"
#include "coupling/analysis/fitting.hpp"

namespace gouge::fit {

struct BandPorosity {
  std::size_t runs_below = 0, runs_above = 0;
  double excess = 0, excess_err = 0;    ///< mean (inside - outside) below the limit: phi_c - phi_qs
  double control = 0, control_err = 0;  ///< the same above the limit
  double critical_inertial_number = 0;  ///< Eq. 11 with `excess`; 0 without runs below or excess <= 0
  Interval critical_inertial_ci;        ///< Eq. 11 at excess -+ 1.96 SE (low end 0 when that is <= 0)
  bool band_signature = false;          ///< excess above control by more than 2 combined standard errors
  std::size_t runs_without_bands = 0;
  double unbanded = 0, unbanded_err = 0;  ///< the difference over runs with no banded frame
};

/// inside / outside: per run, porosity where the shear rate is above / below the mean.
/// Standard errors are the runs' scatter over sqrt(n) (0 for a single run).
/// banded_fraction: per run, the share of its kept frames that are banded.
BandPorosity band_porosity(const std::vector<double>& inertial, const std::vector<double>& inside,
                           const std::vector<double>& outside, const std::vector<double>& banded_fraction, double limit,
                           const continuum::DilatancyLaw& law);

}  // namespace gouge::fit

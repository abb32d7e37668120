#pragma once
// `gouge fit RUN.h5... --model ngf`: the nonlocal fluidity model fitted to the runs' velocity
// profiles and their mu (RBC) or I (SBC), the shear-rate profile compared (coupling/analysis/ngf_fit.hpp); the
// fit file's [model] holds A and the walls' fluidity ratios with their intervals (`_ci95`
// misfit-scaled, `_ci95_stated`, `_ci95_bootstrap` over runs), read by `solve --laws` and
// `compare --laws`; [laws] the laws the continuum ran with (the first run's scene).
#include "coupling/cli/fit_command.hpp"

namespace gouge {

int run_fit_ngf(const FitOptions& options);

}  // namespace gouge

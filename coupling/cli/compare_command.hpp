#pragma once
// `gouge compare`: a result (DEM, or a continuum result for a self-check) against the continuum
// on the same scene with the fitted laws: velocity profile, wall tails, mu (RBC) or I (SBC),
// regime, and the cost of each.
#include <string>
#include <vector>

#include "coupling/analysis/fitting.hpp"

namespace gouge {

struct CompareOptions {
  std::string input;
  std::string laws;                    ///< fit file; empty: the laws stored in the input's scene
  std::string output;                  ///< optional CMP.h5
  std::string model;                   ///< empty: the scene's model kind
  std::vector<std::string> overrides;  ///< --set key=value on the stored scene, after the fit file
};

struct Comparison {
  double profile_rms = 0;                             ///< RMS of v/V difference over y/H
  std::size_t profile_points = 0;                     ///< reference slabs the RMS is taken over
  double profile_worst_y = 0;                         ///< y/H where the difference is largest
  fit::BulkTailFit reference_tail[2], model_tail[2];  ///< bottom, top
  bool rate_controlled = true;
  double reference_friction = 0, model_friction = 0;
  double eq5_friction = 0;  ///< Eq. 5 (the scene's laws) at the reference's I
  double reference_inertial = 0, model_inertial = 0, eq6_inertial = 0;
  std::string reference_regime, criterion_regime, localizing_regime;
  double reference_banded_fraction = -1;  ///< DEM snapshots (-1: none)
  double reference_cpu = 0, model_cpu = 0;
  std::string model;
  std::string model_reason;  ///< why this model: "requested", or auto's evidence
};

Comparison compare(const CompareOptions& options);
int run_compare(const CompareOptions& options);

}  // namespace gouge

#pragma once
// Localization from DEM snapshots, always read against a null.
// Index of a frame: the narrowest window over which the velocity rises by 80% of its jump
// across the layer, as a share of H, and its centre (signed, so sampling noise cannot widen
// it; ~0.8 for uniform shear, ~w/H for a band of width w).
// Null: frames made of the run's time-mean profile plus independent Gaussian noise of the
// measured sampling noise (from the frames' second differences, by the median, so a band's
// edges do not count); a frame is "banded" when its index lies below the 5th percentile of the
// null's. Porosity inside/outside bands follows the paper (Sect. 6): slabs
// shearing faster / slower than the mean rate V/H.
#include <cstdint>
#include <vector>

namespace gouge {

struct LocalizationReport {
  std::vector<double> index, centre;                 ///< per frame (share of H; height)
  double null_threshold = 0;                         ///< 5th percentile of the null's index
  double banded_fraction = 0;                        ///< frames below the threshold
  double centre_spread = 0;                          ///< std of band centres over banded frames (migration)
  double porosity_inside = 0, porosity_outside = 0;  ///< over all frames, gammadot H/V >< 1
  std::size_t frames = 0;
};

/// velocity, porosity: frames x slabs; y: slab centres; wall velocity V and thickness H.
LocalizationReport analyse_localization(const std::vector<std::vector<double>>& velocity,
                                        const std::vector<std::vector<double>>& porosity, const std::vector<double>& y,
                                        double wall_velocity, double thickness, std::uint64_t seed = 1);

/// Index of one profile (share of H).
double localization_index(const std::vector<double>& velocity, const std::vector<double>& y, double thickness,
                          double* centre = nullptr);

}  // namespace gouge

#pragma once
// Localization from DEM snapshots, always read against a null.
// Index of a frame: the narrowest window over which the velocity rises by 80% of its jump
// across the layer, as a share of H, and its centre (signed, so sampling noise cannot widen
// it; ~0.8 for uniform shear, ~w/H for a band of width w).
// A frame is "banded" when its index lies below banded_index (80% of the jump within 60% of
// the layer) and below the 5th percentile of a null: frames made of the run's time-mean profile
// plus independent Gaussian noise of the measured sampling noise (from the frames' second
// differences, by the median, so a band's edges do not count). The null alone is not enough:
// the DEM's profile fluctuations are spatially correlated over tens of d, which white noise
// does not reproduce, and against it 30-50% of frames of distributed runs at I ~ 2e-2 counted
// as banded; a null keeping each frame's spatial power spectrum (random signs of its sine
// coefficients) is as band-like as the bands themselves below 1e-3 and flagged 5-30%. The
// geometric bound 0.6 was set on the H = 96 RBC campaign (data/rbc_H96): no frame of the 8
// runs at I >= 1e-2 (1120 frames, N = 1e-4 and 1e-3) lies below it. Porosity inside/outside
// bands follows the paper (Sect. 6): slabs shearing faster / slower than the mean rate V/H,
// over the slabs farther than the scene's run.wall_exclusion from both walls.
#include <cstdint>
#include <vector>

namespace gouge {

/// Largest index of a banded frame: 80% of the velocity jump within 60% of the layer.
constexpr double banded_index = 0.6;

struct LocalizationReport {
  std::vector<double> index, centre;                 ///< per frame (share of H; height)
  double null_threshold = 0;                         ///< 5th percentile of the null's index
  double banded_fraction = 0;                        ///< frames below banded_index and the null's threshold
  double centre_spread = 0;                          ///< std of band centres over banded frames (migration)
  double porosity_inside = 0, porosity_outside = 0;  ///< over all frames, gammadot H/V >< 1
  std::size_t frames = 0;
};

/// velocity, porosity: frames x slabs; y: slab centres; wall velocity V and thickness H; slabs
/// within wall_exclusion of a wall are left out of the porosity inside / outside.
LocalizationReport analyse_localization(const std::vector<std::vector<double>>& velocity,
                                        const std::vector<std::vector<double>>& porosity, const std::vector<double>& y,
                                        double wall_velocity, double thickness, double wall_exclusion,
                                        std::uint64_t seed = 1);

/// The frames (velocity, porosity: frames x slabs) taken at times in [first_time, last_time]:
/// the band analysis sees only the kept part of a run, never its start-up transient or the
/// stopped tail of a stopped run.
struct Frames {
  std::vector<std::vector<double>> velocity, porosity;
};
Frames frames_between(const std::vector<double>& time, const std::vector<std::vector<double>>& velocity,
                      const std::vector<std::vector<double>>& porosity, double first_time, double last_time);

/// Index of one profile (share of H).
double localization_index(const std::vector<double>& velocity, const std::vector<double>& y, double thickness,
                          double* centre = nullptr);

}  // namespace gouge

#pragma once
// Sample preparation: a dense, relaxed packing between the two walls, at rest.
//
// The paper pre-shears at V = 1e-6 and relaxes, which costs millions of steps. gouge instead
//  1. places the grains on a loose jittered square lattice between the walls,
//  2. drives the top wall down at `compaction_speed` with frictionless grains (mu_g = 0)
//     and a weak background drag until the packing jams
//     (jammed: the wall force averaged over 250 steps exceeds 10 N_prep L),
//  3. settles under 10 N_prep (still frictionless, stronger drag) until wall and grains are
//     still, then
//  4. restores grain friction and settles under N_prep,
//  5. pre-shears at I = 1e-2 over a strain of 2 (RBC) and settles with the wall held.
// Frictionless compaction gives random close packing, denser than any sheared state (porosity
// ~0.16 against phi_qs = 0.186): such a sample has a dilatancy peak and stops under SBC well
// above mu_qs. The short pre-shear replaces the paper's slow one (V = 1e-6, millions of
// steps) and brings the sample to the sheared (critical-state) porosity; tests/dem and
// docs/validation.md check the prepared porosity against phi_qs.
#include <cstdint>
#include <functional>
#include <stdexcept>

#include "dem/scene.hpp"
#include "dem/system.hpp"

namespace gouge::dem {

/// Version of the preparation procedure: part of the sample cache key, raised whenever a
/// change here would give another sample for the same scene and seed.
inline constexpr std::uint32_t preparation_version = 2;

struct PreparationOptions {
  double packing_fraction = 0.83;  ///< target solid fraction used to count grains for H
  double compaction_speed = 0.02;  ///< d/t0
  int threads = 1;
  /// The dense state a prepared sample must reach: its porosity (prepared_porosity) within
  /// `porosity_tolerance` of `dense_porosity`, Eq. 8 at the pre-shear's I = 1e-2 (0.190), for
  /// H >= 16; thinner layers, whose wall layers are most of the measured zone (rough walls
  /// loosen the first 2-3 d), get twice the tolerance.
  double dense_porosity = 0.190;
  double porosity_tolerance = 0.02;
  double tolerance_for(double thickness) const {
    return thickness >= 16.0 ? porosity_tolerance : 2.0 * porosity_tolerance;
  }
};

/// A preparation that did not reach the dense state (the sample is not handed to a run).
struct PreparationFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Porosity of a prepared sample as the check sees it: free grains between the walls, the
/// first min(6, H/4) d at each wall excluded (the wall layers are looser in any packing).
double prepared_porosity(const System& s);

/// Build a prepared sample (time and step reset to 0, all velocities zero). Throws
/// PreparationFailed, saying why, when the result is not within the dense-state band.
System prepare_sample(const SampleSpec& spec, const PreparationOptions& options = {});

/// Relax under normal stress N with background drag until the top wall and the grains are
/// still (or max_steps); returns the steps taken.
std::uint64_t settle(System& s, double normal_stress, double damping, std::uint64_t max_steps);

/// Relax a system at rest under its current loading with background drag for `steps` steps.
void relax(System& s, double damping, std::uint64_t steps);

}  // namespace gouge::dem

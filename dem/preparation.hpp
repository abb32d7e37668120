#pragma once
// Sample preparation: a dense, relaxed packing between the two walls, at rest.
//
// The paper pre-shears at V = 1e-6 and relaxes into a dense, quasistatic state (porosity near
// phi_qs), which costs tens of millions of steps. gouge instead
//  1. places the grains on a loose jittered square lattice between the walls,
//  2. drives the top wall down at `compaction_speed` with frictionless grains (mu_g = 0)
//     and a weak background drag until the packing jams
//     (jammed: the wall force averaged over 250 steps exceeds 10 N_prep L),
//  3. settles under 10 N_prep (still frictionless, stronger drag) until wall and grains are
//     still, then
//  4. restores grain friction and settles under N_prep,
//  5. pre-shears at I = 1e-2 over a strain of 2 (RBC): the critical state of that rate
//     (porosity ~0.190, Eq. 8),
//  6. slows the pre-shear geometrically to I = 1e-3 over 0.3 strain and holds it for 0.2
//     (layer.preshear_slow_*): the porosity follows Eq. 8 down to phi_qs (measured within
//     0.0003 at H = 24-48), and in thick layers, where shear at I = 1e-3 is banded, the layer
//     outside the band compacts below it (0.1816 at H = 96), as the paper's slow pre-shear
//     does; 1.4e6 steps per strain at I = 1e-3 (N = 1e-4) whatever H: about 4.5e5 steps in
//     all, 2.6x the cost of step 5,
//  7. holds the wall and settles (the static relaxation).
// Frictionless compaction alone gives random close packing, denser than any sheared state
// (porosity ~0.16 against phi_qs = 0.186): such a sample has a dilatancy peak and stops under
// SBC well above mu_qs; a sample left at step 5 sits at the critical porosity of I = 1e-2 and
// has no dilatancy peak at all, which biases flow-or-stop near yield toward flowing. tests/dem
// and docs/validation.md check the prepared porosity against phi_qs.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>

#include "dem/scene.hpp"
#include "dem/system.hpp"

namespace gouge::dem {

/// Version of the preparation procedure: part of the sample cache key, raised whenever a
/// change here would give another sample for the same scene and seed.
inline constexpr std::uint32_t preparation_version = 3;

/// Asked between pieces of a long relaxation or preparation: true to stop it (a signal to the
/// process, say). Empty: never stop.
using StopCheck = std::function<bool()>;

/// Thrown when a StopCheck asked a preparation or a settling to stop (nothing it did is kept).
struct StopRequested : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PreparationOptions {
  double packing_fraction = 0.83;  ///< target solid fraction used to count grains for H
  double compaction_speed = 0.02;  ///< d/t0
  int threads = 1;
  /// Looked at every <= 1000 steps; when it says stop, prepare_sample throws StopRequested.
  StopCheck stop_requested;
  /// The dense state a prepared sample must reach: its porosity (prepared_porosity) no looser
  /// than `dense_porosity` + tolerance_for(L, H) and no denser than `dense_porosity` -
  /// `denser_allowance` - the same statistical term. `dense_porosity` is gouge's own phi_qs (Eq. 8
  /// fitted to the H = 96 RBC runs, data/rbc_H96/fit.toml before the runs were judged again:
  /// 0.1865). The loose side is `porosity_tolerance` = 0.006 for a measured zone of at least
  /// 48 x 12 d: the prepared porosity scatters between seeds by about +-0.0015 (L = 48: H = 24
  /// 0.1864 and 0.1866; H = 48 0.1868, 0.1891 and 0.1895) and rough walls (spacing 1.5) add
  /// ~0.004 at H = 24 (0.1912), so a 0.003 margin would refuse a quarter of them (2 of the 8 measured)
  /// (docs/validation.md). It widens as the square root of a smaller zone (a static packing's
  /// porosity scatters as 1/sqrt(area): L = 24, H = 24 gave 0.1832), plus 0.012 for
  /// 16 <= H < 24 and 0.04 below, where the looser wall layers (2-3 d) fill most of the measured
  /// zone (measured 0.193 and 0.199 at L = 48, H = 16; 0.2256 at L = 12, H = 10 between walls of
  /// touching grains). The dense side allows 0.01: the slow pre-shear at I = 1e-3 is banded in
  /// thick layers and the layer outside the band compacts below phi_qs (measured 0.1816 at
  /// H = 96 and at H = 192), as the paper's dense start ("close to random close packing") does;
  /// frictionless random close packing (0.163) lies far below.
  double dense_porosity = 0.1865;
  double porosity_tolerance = 0.006;
  double denser_allowance = 0.01;
  double statistical_tolerance(double length, double thickness) const {
    const double zone = length * std::max(1.0, thickness - 2.0 * std::min(6.0, 0.25 * thickness));
    return porosity_tolerance * std::sqrt(std::max(1.0, 48.0 * 12.0 / zone));
  }
  double tolerance_for(double length, double thickness) const {
    return statistical_tolerance(length, thickness) + (thickness >= 24.0 ? 0.0 : thickness >= 16.0 ? 0.012 : 0.04);
  }
  double lowest(double length, double thickness) const {
    return dense_porosity - denser_allowance - statistical_tolerance(length, thickness);
  }
  double highest(double length, double thickness) const { return dense_porosity + tolerance_for(length, thickness); }
  bool accepts(double length, double thickness, double porosity) const {
    return porosity >= lowest(length, thickness) && porosity <= highest(length, thickness);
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
/// still (or max_steps); returns the steps taken. `stop` is asked every 500 steps (throws
/// StopRequested when it says stop).
std::uint64_t settle(System& s, double normal_stress, double damping, std::uint64_t max_steps,
                     const StopCheck& stop = {});

/// Relax a system at rest under its current loading with background drag for `steps` steps.
void relax(System& s, double damping, std::uint64_t steps);

}  // namespace gouge::dem

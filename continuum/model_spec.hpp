#pragma once
// What a continuum solve needs besides the laws: model kind, grid, nonlocal parameters, wall
// conditions for the fluidity, tolerances. Defaults follow Kamrin & Koval (2012) and the
// scene contract (../shared-contract: [model]).
#include <optional>
#include <string>

#include "continuum/laws.hpp"

namespace gouge::continuum {

enum class ModelKind { local, ngf, localizing, automatic };
enum class WallKind { dirichlet, neumann, robin };
/// Source term of the fluidity equation A^2 d^2 g'' = S(g):
///   kamrin_koval   S = |mu - mu_s| (g - g_loc(mu, P))     (the "safe" steady form, KK 2012)
///   henann_kamrin  S = (mu_loc(I) - mu) g, I from gammadot = mu g   (any local law; HK 2013)
/// Both have the same local fixed point g = g_loc; their tails differ (for the power law the KK
/// decay length is sqrt(b) times the HK one). The localizing model needs henann_kamrin.
enum class FluidityForm { kamrin_koval, henann_kamrin };
/// The local rheology g_loc(mu, P) inverts: Eq. 5 (the RBC law), or Eq. 6 (the SBC law, whose
/// N-dependent shift the paper measured under constant stress: I = I_5(mu) (1 + c_N N^0.3 /
/// (mu - mu_qs)), with the local pressure for N).
enum class LocalRheology { eq5, eq6 };

const char* to_string(ModelKind kind);
/// The kind named local, ngf, localizing or auto; throws std::invalid_argument naming `what`.
ModelKind model_kind_named(const std::string& name, const std::string& what = "model");
const char* to_string(WallKind kind);

struct WallCondition {
  WallKind kind = WallKind::dirichlet;
  double fluidity = 1e-4;                ///< g_w in 1/t0 (dirichlet, robin)
  std::optional<double> wall_friction;   ///< instead: g_w = g_loc(wall_friction, P)
  std::optional<double> fluidity_ratio;  ///< instead: g_w = ratio * g_loc(mu, P)
  double robin_length = 1.0;             ///< robin: g - l dg/dn_in = g_w, l in d
};

struct ModelSpec {
  ModelKind kind = ModelKind::ngf;
  int cells = 256;
  double nonlocal_amplitude = 0.7;  ///< A in xi = A d / |mu - mu_s|^alpha
  double nonlocal_exponent = 0.5;   ///< alpha (KK: 1/2; the paper sees 0.4-0.5)
  FluidityForm form = FluidityForm::kamrin_koval;
  LocalRheology local_law = LocalRheology::eq5;  ///< eq6: kamrin_koval form only (no closed-form mu(I))
  WallCondition bottom, top;
  /// localizing: extra friction needed to shear material below the critical porosity,
  /// mu_loc(I) = mu(I) + barrier * max(0, 1 - (phi(I) - phi_qs) / (phi_c - phi_qs)).
  double dilatancy_barrier = 0.05;
  // Transients (IDA).
  double fluidity_time = 1.0;      ///< t_g in the fluidity equation t_g dg/dt, in inertial times d sqrt(rho/N)
  double dilatancy_strain = 0.05;  ///< porosity relaxes toward phi(I) over this local strain
  double end_strain = 20.0;        ///< transient: stop after this wall strain (or at steady state)
  double relative_tolerance = 1e-6;
  /// IDA, relative to each variable's scale: 0.1 x the default relative_tolerance. The
  /// start-up's local error is the fluidity's at a front moving down from the wall, where g is
  /// far below its scale, and 1e-9 (1e-3 x rtol) spent IDA's steps there without improving the
  /// top friction (docs/continuum.md, "Speed").
  double absolute_tolerance = 1e-7;
  double residual_tolerance = 1e-10;  ///< KINSOL scaled residual norm
  int max_iterations = 200;
  /// Newton's and IDA's band Jacobians: exact (dual-number derivatives of the residual code,
  /// continuum/dual.hpp) or SUNDIALS's internal difference quotients (the slower reference).
  bool exact_jacobian = true;
  /// Accuracy `auto` must reach on the quantity asked (relative), see docs/continuum.md.
  double auto_accuracy = 0.02;
  /// Where `auto` has cross-validated evidence (data/model_accuracy.toml): the largest RMS of
  /// v/V against the DEM's profile a model may have to be chosen, beside auto_accuracy.
  double auto_profile_accuracy = 0.02;
};

/// Throws std::invalid_argument naming the scene key for the first bad value.
void validate(const ModelSpec& model, const Laws& laws);

}  // namespace gouge::continuum

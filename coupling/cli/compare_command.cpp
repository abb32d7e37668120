#include "coupling/cli/compare_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "coupling/analysis/localization.hpp"
#include "coupling/io/hdf5_io.hpp"
#include "coupling/io/result_reader.hpp"
#include "coupling/runs/continuum_run.hpp"
#include "coupling/runs/dem_result.hpp"

namespace gouge {

namespace {

/// Linear interpolation of (x, f) at xq (clamped).
double interpolate(const std::vector<double>& x, const std::vector<double>& f, double xq) {
  if (xq <= x.front()) return f.front();
  if (xq >= x.back()) return f.back();
  const auto it = std::upper_bound(x.begin(), x.end(), xq);
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  const double w = (xq - x[k - 1]) / (x[k] - x[k - 1]);
  return f[k - 1] + w * (f[k] - f[k - 1]);
}

}  // namespace

Comparison compare(const CompareOptions& o) {
  const ResultFile ref = read_result(o.input);
  Scene scene = ref.scene;
  if (!o.laws.empty()) apply_fit_file(scene, o.laws);
  if (!o.overrides.empty()) scene = parse_scene(to_toml(scene), o.overrides, o.input + ":/scene");
  const double H = ref.get("thickness");
  scene.dem.sample.layer.thickness = H;  // the measured, dilated thickness
  Comparison c;
  c.rate_controlled = scene.dem.loading.mode == dem::LoadingMode::rate;
  if (c.rate_controlled) {
    // Drive the model at the measured wall velocity.
    scene.dem.loading.inertial_number.reset();
    scene.dem.loading.wall_velocity = ref.get("wall_velocity");
  }
  std::optional<continuum::ModelKind> kind;
  if (!o.model.empty()) kind = continuum::model_kind_named(o.model, "--model");
  const ContinuumRun model = run_continuum(scene, kind, false);
  if (model.state == "failed") throw std::runtime_error("continuum solve failed: " + model.profile.message);
  c.model = continuum::to_string(model.model);
  c.model_reason = model.reason;
  const auto& p = model.profile;
  // Profiles in y/H and v/V.
  const double V_ref = ref.get("wall_velocity"), V_model = p.wall_velocity;
  std::vector<double> ym(p.y.size()), vm(p.y.size());
  for (std::size_t k = 0; k < p.y.size(); ++k) ym[k] = p.y[k] / p.thickness, vm[k] = p.velocity[k] / V_model;
  double sum = 0, worst = -1;
  std::size_t used = 0;
  for (std::size_t k = 0; k < ref.y.size(); ++k) {
    const double s = ref.y[k] / H;
    if (s > 1.0) continue;
    const double d = ref.velocity_x[k] / V_ref - interpolate(ym, vm, s);
    sum += d * d;
    ++used;
    if (std::abs(d) > worst) worst = std::abs(d), c.profile_worst_y = s;
  }
  c.profile_rms = used ? std::sqrt(sum / used) : 0.0;
  c.profile_points = used;
  // Tails at each wall, by the routine `gouge fit` uses (bulk and decay length together, no cut
  // on the length), on both profiles: the DEM's with its errors, the model's unweighted.
  const std::vector<double> ref_rate_err = fit::shear_rate_errors(ref.y, ref.velocity_x_err);
  for (int wall = 0; wall < 2; ++wall) {
    c.reference_tail[wall] = fit::fit_tail_with_bulk(ref.y, ref.shear_rate, ref_rate_err, H, wall);
    c.model_tail[wall] = fit::fit_tail_with_bulk(p.y, p.shear_rate, {}, p.thickness, wall);
  }
  c.reference_friction = ref.get("friction");
  c.model_friction = p.friction;
  c.reference_inertial = ref.get("inertial_number");
  c.model_inertial = p.inertial_number;
  c.eq5_friction = continuum::friction(scene.laws.friction, c.reference_inertial);
  if (!c.rate_controlled)
    c.eq6_inertial = continuum::sbc_inertial_number(scene.laws, c.reference_friction, scene.dem.loading.normal_stress);
  // Regimes.
  const double ic = continuum::critical_inertial_number(scene.laws);
  c.criterion_regime = c.reference_inertial < ic ? "localized" : "distributed";
  if (!ref.snapshot_velocity.empty()) {
    const LocalizationReport loc = io::result_localization(ref);
    c.reference_banded_fraction = loc.banded_fraction;
    c.reference_regime = loc.banded_fraction > 0.5 ? "localized" : "distributed";
  } else {
    c.reference_regime = model.band_fraction < 0.5 ? "localized" : "distributed";
  }
  if (c.rate_controlled) {
    const ContinuumRun loc_model = run_continuum(scene, continuum::ModelKind::localizing, false);
    c.localizing_regime =
        loc_model.state == "failed" ? "failed" : (loc_model.band_fraction < 0.5 ? "localized" : "distributed");
  } else {
    c.localizing_regime = "n/a (SBC)";
  }
  c.reference_cpu = ref.get("cpu_seconds");
  c.model_cpu = model.cpu_seconds;
  return c;
}

int run_compare(const CompareOptions& o) {
  const Comparison c = compare(o);
  std::printf("compare %s against %s:\n", o.input.c_str(), c.model.c_str());
  if (c.model_reason != "requested") std::printf("  model chosen by auto: %s\n", c.model_reason.c_str());
  std::printf("  velocity profile: RMS(v/V) difference %.4f over %zu slabs, largest at y/H = %.3f\n", c.profile_rms,
              c.profile_points, c.profile_worst_y);
  const char* wall_name[2] = {"bottom", "top"};
  auto verdict = [](const fit::BulkTailFit& t) {
    return t.status != fit::FitStatus::converged ? fit::to_string(t.status) : t.resolved ? "resolved" : "not resolved";
  };
  for (int w = 0; w < 2; ++w)
    std::printf("  tail decay length at the %s wall: reference %.3g +- %.2g d (%s), model %.3g +- %.2g d (%s)\n",
                wall_name[w], c.reference_tail[w].length, c.reference_tail[w].length_err, verdict(c.reference_tail[w]),
                c.model_tail[w].length, c.model_tail[w].length_err, verdict(c.model_tail[w]));
  if (c.rate_controlled)
    std::printf("  RBC: mu reference %.4f, model %.4f, Eq. 5 at the reference's I %.4f\n", c.reference_friction,
                c.model_friction, c.eq5_friction);
  else
    std::printf("  SBC: I reference %.4g, model %.4g, Eq. 6 (N shift) %.4g\n", c.reference_inertial, c.model_inertial,
                c.eq6_inertial);
  std::printf("  regime: reference %s", c.reference_regime.c_str());
  if (c.reference_banded_fraction >= 0) std::printf(" (%.0f%% of frames banded)", 100 * c.reference_banded_fraction);
  std::printf(", criterion I vs I_c %s, localizing model %s\n", c.criterion_regime.c_str(),
              c.localizing_regime.c_str());
  std::printf("  cost: reference %.3g CPU s, model %.3g CPU s (ratio %.3g)\n", c.reference_cpu, c.model_cpu,
              c.model_cpu > 0 ? c.reference_cpu / c.model_cpu : 0.0);
  if (!o.output.empty()) {
    {
      io::H5Handle file = io::create_memory_file();
      io::H5Handle g = io::create_group(file, "comparison");
      io::write_attribute(g, "reference", o.input);
      io::write_attribute(g, "model", c.model);
      io::write_attribute(g, "model_reason", c.model_reason);
      io::write_attribute(g, "profile_rms", c.profile_rms);
      io::write_attribute(g, "profile_worst_y", c.profile_worst_y);
      io::write_attribute(g, "tail_reference_bottom", c.reference_tail[0].length);
      io::write_attribute(g, "tail_reference_top", c.reference_tail[1].length);
      io::write_attribute(g, "tail_model_bottom", c.model_tail[0].length);
      io::write_attribute(g, "tail_model_top", c.model_tail[1].length);
      io::write_attribute(g, "friction_reference", c.reference_friction);
      io::write_attribute(g, "friction_model", c.model_friction);
      io::write_attribute(g, "inertial_reference", c.reference_inertial);
      io::write_attribute(g, "inertial_model", c.model_inertial);
      io::write_attribute(g, "regime_reference", c.reference_regime);
      io::write_attribute(g, "regime_criterion", c.criterion_regime);
      io::write_attribute(g, "regime_localizing", c.localizing_regime);
      io::write_attribute(g, "cpu_reference", c.reference_cpu);
      io::write_attribute(g, "cpu_model", c.model_cpu);
      g = io::H5Handle();
      io::save_memory_file(file, o.output);
    }
  }
  return 0;
}

}  // namespace gouge

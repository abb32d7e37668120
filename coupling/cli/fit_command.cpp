#include "coupling/cli/fit_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "coupling/io/checkpoint.hpp"
#include "coupling/io/result_reader.hpp"

namespace gouge {

FitReport fit_runs(const FitOptions& o) {
  if (o.inputs.empty()) throw std::invalid_argument("gouge fit: no result files given (the fit set is empty)");
  FitReport report;
  std::vector<double> I_rbc, mu_rbc, mu_err, I_all, phi, phi_err;
  std::vector<std::size_t> rbc_group, all_group;  // replicate groups: the same scene but for run.seed
  std::map<std::string, std::size_t> groups;
  std::vector<double> sbc_mu, sbc_N, sbc_I, sbc_I_err;
  std::vector<double> band_I, inside, outside;
  std::vector<double> tail_mu, tail_length, tail_err, wall_ratio;
  if (!(o.band_inertial_limit > 0))
    throw std::invalid_argument("--band-below = " + std::to_string(o.band_inertial_limit) + ": allowed range (0, inf)");
  for (const auto& path : o.inputs) {
    const ResultFile r = read_result(path);
    if (r.engine != "dem")
      throw std::invalid_argument(path + ": a " + r.engine + " result; gouge fit takes DEM results");
    if (r.state != "steady") {
      std::fprintf(stderr, "gouge fit: skipping %s (state %s)\n", path.c_str(), r.state.c_str());
      continue;
    }
    ++report.runs;
    Scene replicate = r.scene;
    replicate.dem.sample.seed = 0;
    const std::size_t group = groups.emplace(to_toml(replicate), groups.size()).first->second;
    all_group.push_back(group);
    const double I = r.get("inertial_number");
    I_all.push_back(I);
    phi.push_back(r.get("porosity"));
    phi_err.push_back(std::max(r.get("porosity_err"), 1e-5));
    if (r.scene.dem.loading.mode == dem::LoadingMode::rate) {
      I_rbc.push_back(I);
      mu_rbc.push_back(r.get("friction"));
      mu_err.push_back(std::max(r.get("friction_err"), 1e-4));
      rbc_group.push_back(group);
    } else {
      sbc_mu.push_back(r.get("friction"));
      sbc_N.push_back(r.get("normal_stress"));
      sbc_I.push_back(I);
      // The wall velocity's batch error; files from before it was stored: 5%. Floor 0.5%.
      const double err = r.has("inertial_number_err") ? r.get("inertial_number_err") : 0.05 * I;
      sbc_I_err.push_back(std::max(err, 0.005 * I));
    }
    // Tails at both walls, by the routine `compare` uses, against the centre's rate. A tail
    // counts when it has >= 5 slabs and decays within the layer (length <= H/8: e^-4 by the
    // centre), so that the centre is the bulk flow the tails are measured against.
    const double H = r.get("thickness"), bulk = fit::central_shear_rate(r.y, r.shear_rate, H);
    for (int wall = 0; wall < 2 && bulk > 0; ++wall) {
      const fit::TailFit t = fit::fit_tail(r.y, r.shear_rate, H, wall, bulk, 0.4 * H);
      if (t.status != fit::FitStatus::converged || t.points < 5 || t.length > H / 8) continue;
      tail_mu.push_back(r.get("friction"));
      tail_length.push_back(t.length);
      tail_err.push_back(t.length_err);
      wall_ratio.push_back(1.0 + t.amplitude / bulk);
    }
    if (r.has("porosity_inside_band") && r.get("porosity_inside_band") > 0 && r.get("porosity_outside_band") > 0) {
      band_I.push_back(I);
      inside.push_back(r.get("porosity_inside_band"));
      outside.push_back(r.get("porosity_outside_band"));
    }
  }
  if (report.runs == 0)
    throw std::invalid_argument("gouge fit: none of the files holds a steady run (the fit set is empty)");
  report.inertial_min = *std::min_element(I_all.begin(), I_all.end());
  report.inertial_max = *std::max_element(I_all.begin(), I_all.end());
  // Errors include the sample-to-sample scatter the replicates show, added in quadrature to
  // every run's time-batch error (runs without replicates get the pooled value too).
  report.friction_scatter = fit::sample_scatter(mu_rbc, mu_err, rbc_group);
  report.porosity_scatter = fit::sample_scatter(phi, phi_err, all_group);
  for (double& e : mu_err) e = std::hypot(e, report.friction_scatter.sigma);
  for (double& e : phi_err) e = std::hypot(e, report.porosity_scatter.sigma);
  auto power = [&](const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& s, double c,
                   double a, double b) {
    return o.bootstrap > 0 ? fit::fit_power_law_bootstrap(x, y, s, c, a, b, o.bootstrap, 1)
                           : fit::fit_power_law(x, y, s, c, a, b);
  };
  report.friction = power(I_rbc, mu_rbc, mu_err, 0.258, 0.85, 0.81);
  report.porosity = power(I_all, phi, phi_err, 0.1858, 0.224, 0.85);
  const double mu_qs = report.friction.status == fit::FitStatus::converged ? report.friction.offset : 0.258;
  const double a = report.friction.status == fit::FitStatus::converged ? report.friction.amplitude : 0.85;
  const double b = report.friction.status == fit::FitStatus::converged ? report.friction.exponent : 0.81;
  report.c_N = fit::fit_sbc_shift(sbc_mu, sbc_N, sbc_I, sbc_I_err, mu_qs, a, b, 0.3);
  continuum::DilatancyLaw dilatancy;  // the paper's Eq. 8 unless the fit converged
  if (report.porosity.status == fit::FitStatus::converged)
    dilatancy = {report.porosity.offset, report.porosity.amplitude, report.porosity.exponent};
  report.tails = fit::fit_tail_scaling(tail_mu, tail_length, tail_err, mu_qs);
  report.tail_count = tail_length.size();
  report.tails_at_kk = fit::fit_tail_amplitude(tail_mu, tail_length, tail_err, mu_qs, 0.5);
  const fit::MeanError ratio = fit::mean_with_error(wall_ratio);
  report.wall_fluidity_ratio = ratio.mean;
  report.wall_fluidity_ratio_err = ratio.error;
  report.band_inertial_limit = o.band_inertial_limit;
  report.band = fit::band_porosity(band_I, inside, outside, o.band_inertial_limit, dilatancy);
  return report;
}

std::string fit_file_text(const FitReport& r) {
  std::ostringstream t;
  t.precision(8);
  t << "# gouge fit: laws fitted to " << r.runs << " DEM runs (95% confidence intervals)\n[laws]\n";
  auto put = [&](const char* key, double v, fit::Interval ci) {
    t << key << " = " << v << "\n" << key << "_ci95 = [" << ci.low << ", " << ci.high << "]\n";
  };
  if (r.friction.status == fit::FitStatus::converged) {
    put("mu_qs", r.friction.offset, r.friction.offset_ci);
    put("mu_a", r.friction.amplitude, r.friction.amplitude_ci);
    put("mu_b", r.friction.exponent, r.friction.exponent_ci);
  }
  if (r.porosity.status == fit::FitStatus::converged) {
    put("phi_qs", r.porosity.offset, r.porosity.offset_ci);
    put("phi_a", r.porosity.amplitude, r.porosity.amplitude_ci);
    put("phi_b", r.porosity.exponent, r.porosity.exponent_ci);
  }
  if (r.c_N.status == fit::FitStatus::converged) put("c_N", r.c_N.value, r.c_N.ci);
  const fit::BandPorosity& b = r.band;
  if (b.runs_below > 0)
    put("critical_porosity_excess", b.excess, {b.excess - 1.96 * b.excess_err, b.excess + 1.96 * b.excess_err});
  t << "\n[fit]\nruns = " << r.runs
    << "\nchi2_dof = " << (r.friction.status == fit::FitStatus::converged ? r.friction.chi2_dof : 0.0)
    << "\nchi2_dof_porosity = " << (r.porosity.status == fit::FitStatus::converged ? r.porosity.chi2_dof : 0.0)
    << "\ninertial_number_range = [" << r.inertial_min << ", " << r.inertial_max << "]\n"
    << "friction_status = \"" << fit::to_string(r.friction.status) << "\"\nporosity_status = \""
    << fit::to_string(r.porosity.status) << "\"\nc_N_status = \"" << fit::to_string(r.c_N.status) << "\"\n";
  t << "# sample-to-sample scatter from replicate runs (same scene, another seed), added in quadrature to every "
       "run's batch error\nreplicate_groups = "
    << r.friction_scatter.groups << "\nreplicate_runs = " << r.friction_scatter.runs
    << "\nsample_scatter_friction = " << r.friction_scatter.sigma
    << "\nreplicate_groups_porosity = " << r.porosity_scatter.groups
    << "\nsample_scatter_porosity = " << r.porosity_scatter.sigma << "\n";
  t << "tails = " << r.tail_count << "\ntail_scaling_status = \"" << fit::to_string(r.tails.status) << "\"\n";
  if (r.tails.status == fit::FitStatus::converged)
    t << "tail_exponent = " << r.tails.alpha << "\ntail_exponent_err = " << r.tails.alpha_err
      << "\ntail_amplitude = " << r.tails.prefactor << "\n";
  if (r.tails_at_kk.status == fit::FitStatus::converged)
    t << "tail_amplitude_kk = " << r.tails_at_kk.prefactor
      << "\ntail_amplitude_kk_err = " << r.tails_at_kk.prefactor_err << "\n";
  // Porosity inside - outside fast zones (Sect. 6): runs below the limit, and the control above.
  t << "band_inertial_limit = " << r.band_inertial_limit << "\nband_runs_below = " << b.runs_below
    << "\nband_runs_above = " << b.runs_above << "\nporosity_difference_below = " << b.excess
    << "\nporosity_difference_below_err = " << b.excess_err << "\nporosity_difference_above = " << b.control
    << "\nporosity_difference_above_err = " << b.control_err
    << "\ncritical_inertial_number = " << b.critical_inertial_number << "\ncritical_inertial_number_ci95 = ["
    << b.critical_inertial_ci.low << ", " << b.critical_inertial_ci.high << "]\n"
    << "# band_signature: the difference below the limit exceeds the one above by > 2 standard errors\n"
    << "band_signature = " << (b.band_signature ? "true" : "false") << "\n";
  // The NGF parameters the tails give, from >= 3 tails. The free exponent is used only when the
  // tails resolve it (alpha > 2 standard errors and within the model's (0, 2]); otherwise A is
  // the one matching the tails at Kamrin-Koval's alpha = 1/2, so that `--laws` never receives a
  // value the model refuses or a scaling the data do not support.
  if (r.tail_count >= 3 && r.wall_fluidity_ratio > 0) {
    const bool resolved =
        r.tails.status == fit::FitStatus::converged && r.tails.alpha > 2 * r.tails.alpha_err && r.tails.alpha <= 2;
    const bool kk = !resolved && r.tails_at_kk.status == fit::FitStatus::converged;
    t << "\n# NGF from the DEM's boundary tails (" << r.tail_count << " tails): xi = A d (mu - mu_qs)^-alpha, "
      << (resolved ? "alpha fitted"
          : kk     ? "alpha = 1/2 (the tails do not resolve it)"
                   : "A and alpha not fitted")
      << "; g_w = ratio g_loc(mu)\n[model]\n";
    if (resolved)
      t << "nonlocal_amplitude = " << r.tails.prefactor << "\nnonlocal_exponent = " << r.tails.alpha << "\n";
    else if (kk)
      t << "nonlocal_amplitude = " << r.tails_at_kk.prefactor << "\nnonlocal_exponent = 0.5\n";
    t << "wall_fluidity_ratio = " << r.wall_fluidity_ratio
      << "\nwall_fluidity_ratio_err = " << r.wall_fluidity_ratio_err << "\n";
  }
  return t.str();
}

int run_fit(const FitOptions& o) {
  const FitReport r = fit_runs(o);
  io::write_file_atomically(o.output, fit_file_text(r));
  std::printf("fit %s: runs=%zu mu: %s", o.output.c_str(), r.runs, fit::to_string(r.friction.status));
  if (r.friction.status == fit::FitStatus::converged)
    std::printf(" mu_qs=%.4f a=%.3f b=%.3f chi2/dof=%.2f", r.friction.offset, r.friction.amplitude, r.friction.exponent,
                r.friction.chi2_dof);
  else
    std::printf(" (%s)", r.friction.message.c_str());
  if (r.friction_scatter.groups > 0)
    std::printf(" (sample scatter %.4f from %zu replicate groups)", r.friction_scatter.sigma,
                r.friction_scatter.groups);
  std::printf("; phi: %s", fit::to_string(r.porosity.status));
  if (r.porosity.status == fit::FitStatus::converged)
    std::printf(" phi_qs=%.5f a=%.3f b=%.3f", r.porosity.offset, r.porosity.amplitude, r.porosity.exponent);
  else
    std::printf(" (%s)", r.porosity.message.c_str());
  if (r.c_N.status == fit::FitStatus::converged) std::printf("; c_N=%.3f", r.c_N.value);
  if (r.tails.status == fit::FitStatus::converged)
    std::printf("; tails (%zu): alpha=%.2f+-%.2f A=%.3g (A=%.3g+-%.2g at alpha 1/2) g_w/g_loc=%.2f+-%.2f", r.tail_count,
                r.tails.alpha, r.tails.alpha_err, r.tails.prefactor, r.tails_at_kk.prefactor,
                r.tails_at_kk.prefactor_err, r.wall_fluidity_ratio, r.wall_fluidity_ratio_err);
  if (r.band.runs_below > 0)
    std::printf("; phi_in-phi_out %.4f+-%.4f (%zu runs I<%.3g) vs %.4f+-%.4f (%zu above): I_c=%.3g, %s", r.band.excess,
                r.band.excess_err, r.band.runs_below, r.band_inertial_limit, r.band.control, r.band.control_err,
                r.band.runs_above, r.band.critical_inertial_number,
                r.band.band_signature ? "a band signature" : "no band signature");
  std::printf("\n");
  const bool none = r.friction.status != fit::FitStatus::converged && r.porosity.status != fit::FitStatus::converged;
  if (none) {
    std::fprintf(stderr, "gouge fit: no law could be fitted (%s; %s)\n", r.friction.message.c_str(),
                 r.porosity.message.c_str());
    return 1;
  }
  return 0;
}

}  // namespace gouge

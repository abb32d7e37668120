#include "coupling/cli/fit_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "coupling/cli/fit_ngf_command.hpp"
#include "coupling/io/checkpoint.hpp"
#include "coupling/io/result_reader.hpp"

namespace gouge {

namespace {

/// What the fits take from the result files, one entry per steady run (tails: per wall).
struct FitPoints {
  std::vector<double> I_rbc, mu_rbc, mu_err, I_all, phi, phi_err;
  std::vector<std::size_t> rbc_group, all_group;  // replicate groups: one physical scene
  std::vector<double> sbc_mu, sbc_N, sbc_I, sbc_I_err;
  std::vector<double> band_I, inside, outside, banded;
  std::vector<double> tail_mu, tail_length, tail_err, wall_ratio;
  std::vector<bool> tail_resolved;
  std::size_t tails_resolved = 0;
};

/// The physical scene of a run: its scene but for the seed and the run-control keys.
std::string physical_scene(const Scene& scene) {
  Scene s = scene;
  s.dem.sample.seed = 0;
  dem::reset_run_control(s.dem.run);
  return to_toml(s);
}

void add_laws(FitPoints& p, const ResultFile& r, std::size_t group) {
  const double I = r.get("inertial_number");
  p.all_group.push_back(group);
  p.I_all.push_back(I);
  p.phi.push_back(r.get("porosity"));
  p.phi_err.push_back(std::max(r.get("porosity_err"), 1e-5));
  if (r.scene.dem.loading.mode == dem::LoadingMode::rate) {
    p.I_rbc.push_back(I);
    p.mu_rbc.push_back(r.get("friction"));
    p.mu_err.push_back(std::max(r.get("friction_err"), 1e-4));
    p.rbc_group.push_back(group);
  } else {
    p.sbc_mu.push_back(r.get("friction"));
    p.sbc_N.push_back(r.get("normal_stress"));
    p.sbc_I.push_back(I);
    // The wall velocity's error; files from before it was stored: 5%. Floor 0.5%.
    const double err = r.has("inertial_number_err") ? r.get("inertial_number_err") : 0.05 * I;
    p.sbc_I_err.push_back(std::max(err, 0.005 * I));
  }
}

/// Tails at both walls, each fitted with its bulk level (no cut on the length).
void add_tails(FitPoints& p, const ResultFile& r) {
  const double H = r.get("thickness");
  const std::vector<double> rate_err = fit::shear_rate_errors(r.y, r.velocity_x_err);
  for (int wall = 0; wall < 2; ++wall) {
    const fit::BulkTailFit t = fit::fit_tail_with_bulk(r.y, r.shear_rate, rate_err, H, wall);
    if (t.status != fit::FitStatus::converged || !(t.length > 0)) continue;
    p.tail_mu.push_back(r.get("friction"));
    p.tail_length.push_back(t.length);
    p.tail_err.push_back(t.length_err);
    p.tail_resolved.push_back(t.resolved);
    if (t.resolved && t.bulk > 0) {
      ++p.tails_resolved;
      p.wall_ratio.push_back(1.0 + t.amplitude / t.bulk);
    }
  }
}

void add_band(FitPoints& p, const ResultFile& r) {
  if (r.has("porosity_inside_band") && r.get("porosity_inside_band") > 0 && r.get("porosity_outside_band") > 0) {
    p.band_I.push_back(r.get("inertial_number"));
    p.inside.push_back(r.get("porosity_inside_band"));
    p.outside.push_back(r.get("porosity_outside_band"));
    p.banded.push_back(r.has("banded_fraction") ? r.get("banded_fraction") : 0.0);
  }
}

}  // namespace

std::vector<ResultFile> read_steady_dem_runs(const std::vector<std::string>& inputs, std::size_t& skipped,
                                             bool transient, std::size_t* transient_taken) {
  std::vector<ResultFile> out;
  for (const auto& path : inputs) {
    ResultFile r = read_result(path);
    if (r.engine != "dem")
      throw std::invalid_argument(path + ": a " + r.engine + " result; gouge fit takes DEM results");
    if (transient && r.state == "transient") {
      std::fprintf(stderr, "gouge fit: taking %s though it is transient (--include-transient)\n", path.c_str());
      if (transient_taken) ++*transient_taken;
    } else if (r.state != "steady") {
      std::fprintf(stderr, "gouge fit: skipping %s (state %s)\n", path.c_str(), r.state.c_str());
      ++skipped;
      continue;
    }
    out.push_back(std::move(r));
  }
  return out;
}

namespace {

FitPoints collect(const FitOptions& o, FitReport& report) {
  FitPoints p;
  std::map<std::string, std::size_t> groups;
  for (const ResultFile& r :
       read_steady_dem_runs(o.inputs, report.skipped, o.include_transient, &report.transient_included)) {
    ++report.runs;
    (r.scene.dem.loading.mode == dem::LoadingMode::rate ? report.runs_rbc : report.runs_sbc)++;
    const std::size_t group = groups.emplace(physical_scene(r.scene), groups.size()).first->second;
    add_laws(p, r, group);
    add_tails(p, r);
    add_band(p, r);
  }
  return p;
}

}  // namespace

FitReport fit_runs(const FitOptions& o) {
  if (o.inputs.empty()) throw std::invalid_argument("gouge fit: no result files given (the fit set is empty)");
  if (!(o.band_inertial_limit > 0))
    throw std::invalid_argument("--band-below = " + std::to_string(o.band_inertial_limit) + ": allowed range (0, inf)");
  if (o.bootstrap < 0 || o.bootstrap > 100000)
    throw std::invalid_argument("--bootstrap = " + std::to_string(o.bootstrap) + ": allowed range [0, 100000]");
  FitReport report;
  FitPoints p = collect(o, report);
  if (report.runs == 0)
    throw std::invalid_argument("gouge fit: none of the files holds a steady run (the fit set is empty)");
  report.inertial_min = *std::min_element(p.I_all.begin(), p.I_all.end());
  report.inertial_max = *std::max_element(p.I_all.begin(), p.I_all.end());
  // Errors include the sample-to-sample scatter the replicates show, added in quadrature to
  // every run's own error (runs without replicates get the pooled value too).
  report.friction_scatter = fit::sample_scatter(p.mu_rbc, p.mu_err, p.rbc_group);
  report.porosity_scatter = fit::sample_scatter(p.phi, p.phi_err, p.all_group);
  for (double& e : p.mu_err) e = std::hypot(e, report.friction_scatter.sigma);
  for (double& e : p.phi_err) e = std::hypot(e, report.porosity_scatter.sigma);
  report.friction = fit::fit_power_law(p.I_rbc, p.mu_rbc, p.mu_err, 0.258, 0.85, 0.81);
  fit::bootstrap_over_groups(report.friction, p.I_rbc, p.mu_rbc, p.mu_err, p.rbc_group, o.bootstrap, 1);
  report.porosity = fit::fit_power_law(p.I_all, p.phi, p.phi_err, 0.1858, 0.224, 0.85);
  fit::bootstrap_over_groups(report.porosity, p.I_all, p.phi, p.phi_err, p.all_group, o.bootstrap, 2);
  const bool mu_fitted = report.friction.status == fit::FitStatus::converged;
  const double mu_qs = mu_fitted ? report.friction.offset : 0.258;
  const double a = mu_fitted ? report.friction.amplitude : 0.85;
  const double b = mu_fitted ? report.friction.exponent : 0.81;
  report.c_N = fit::fit_sbc_shift(p.sbc_mu, p.sbc_N, p.sbc_I, p.sbc_I_err, mu_qs, a, b, 0.3);
  continuum::DilatancyLaw dilatancy;  // the paper's Eq. 8 unless the fit converged
  if (report.porosity.status == fit::FitStatus::converged)
    dilatancy = {report.porosity.offset, report.porosity.amplitude, report.porosity.exponent};
  report.tails = fit::fit_tail_scaling(p.tail_mu, p.tail_length, p.tail_err, mu_qs);
  report.tail_count = p.tail_length.size();
  report.tail_friction = p.tail_mu;
  report.tail_length = p.tail_length;
  report.tail_length_err = p.tail_err;
  report.tail_resolved = p.tail_resolved;
  report.tails_resolved = p.tails_resolved;
  report.tails_at_kk = fit::fit_tail_amplitude(p.tail_mu, p.tail_length, p.tail_err, mu_qs, 0.5);
  const fit::MeanError ratio = fit::mean_with_error(p.wall_ratio);
  report.wall_fluidity_ratio = ratio.mean;
  report.wall_fluidity_ratio_err = ratio.error;
  report.band_inertial_limit = o.band_inertial_limit;
  report.band = fit::band_porosity(p.band_I, p.inside, p.outside, p.banded, o.band_inertial_limit, dilatancy);
  return report;
}

namespace {

std::string interval_text(fit::Interval ci) {
  std::ostringstream t;
  t.precision(8);
  t << "[" << ci.low << ", " << ci.high << "]";
  return t.str();
}

/// One parameter of a power law: the value, the interval to quote, the stated-error and the
/// bootstrap ones.
void put_parameter(std::ostream& t, const char* key, double value, fit::Interval ci, fit::Interval stated,
                   fit::Interval bootstrap, bool has_bootstrap) {
  t << key << " = " << value << "\n"
    << key << "_ci95 = " << interval_text(ci) << "\n"
    << key << "_ci95_stated = " << interval_text(stated) << "\n";
  if (has_bootstrap) t << key << "_ci95_bootstrap = " << interval_text(bootstrap) << "\n";
}

/// A converged fit whose 95% interval (misfit-scaled) is wider than twice a parameter's value
/// does not determine the law: it is written as a comment, not as [laws] keys, so that
/// `--laws` keeps the scene's law instead of an unresolved one (a porosity law fitted to a few
/// steady runs came out as phi_qs = -0.035, interval [-4.1, 4.0]).
bool resolved(const fit::PowerLawFit& f) {
  const std::pair<double, fit::Interval> p[] = {
      {f.offset, f.offset_ci}, {f.amplitude, f.amplitude_ci}, {f.exponent, f.exponent_ci}};
  for (const auto& [value, ci] : p)
    if (!(ci.high - ci.low < 2.0 * std::abs(value))) return false;
  return true;
}

void put_power_law(std::ostream& t, const fit::PowerLawFit& f, const char* offset, const char* amplitude,
                   const char* exponent) {
  if (f.status != fit::FitStatus::converged) return;
  if (!resolved(f)) {
    t << "# not resolved (a 95% interval wider than twice its value), the scene's law kept: " << offset << " = "
      << f.offset << " " << interval_text(f.offset_ci) << ", " << amplitude << " = " << f.amplitude << " "
      << interval_text(f.amplitude_ci) << ", " << exponent << " = " << f.exponent << " " << interval_text(f.exponent_ci)
      << "\n";
    return;
  }
  const bool boot = f.bootstrap_resamples >= 20;
  put_parameter(t, offset, f.offset, f.offset_ci, f.offset_ci_stated, f.offset_ci_bootstrap, boot);
  put_parameter(t, amplitude, f.amplitude, f.amplitude_ci, f.amplitude_ci_stated, f.amplitude_ci_bootstrap, boot);
  put_parameter(t, exponent, f.exponent, f.exponent_ci, f.exponent_ci_stated, f.exponent_ci_bootstrap, boot);
}

void laws_section(std::ostream& t, const FitReport& r) {
  t << "[laws]\n";
  put_power_law(t, r.friction, "mu_qs", "mu_a", "mu_b");
  put_power_law(t, r.porosity, "phi_qs", "phi_a", "phi_b");
  if (r.c_N.status == fit::FitStatus::converged)
    t << "c_N = " << r.c_N.value << "\nc_N_ci95 = " << interval_text(r.c_N.ci)
      << "\nc_N_ci95_stated = " << interval_text(r.c_N.ci_stated) << "\n";
  const fit::BandPorosity& b = r.band;
  if (b.runs_below > 0)
    t << "critical_porosity_excess = " << b.excess << "\ncritical_porosity_excess_ci95 = "
      << interval_text({b.excess - 1.96 * b.excess_err, b.excess + 1.96 * b.excess_err}) << "\n";
}

/// The paper's values (95% intervals as printed): Eq. 5, Eq. 8, c_N of Eq. 6 and Eq. 12.
struct PaperValue {
  const char* key;
  double value, half_width;
};
constexpr PaperValue paper_values[] = {
    {"mu_qs", 0.258, 0.002}, {"mu_a", 0.85, 0.05},  {"mu_b", 0.81, 0.04}, {"phi_qs", 0.1858, 0.0004},
    {"phi_a", 0.224, 0.004}, {"phi_b", 0.85, 0.02}, {"c_N", 0.17, 0.03},  {"critical_porosity_excess", 3.2e-3, 0.7e-3}};

void paper_section(std::ostream& t, const FitReport& r) {
  t << "\n# Against the paper: \"consistent\" when gouge's 95% interval (_ci95) overlaps the paper's and is\n"
       "# at most 3x as wide, \"differs\" when they do not overlap, else \"not decided\"; width_ratio is\n"
       "# gouge's width over the paper's.\n[paper]\n";
  const fit::BandPorosity& b = r.band;
  auto gouge_interval = [&](const std::string& key, fit::Interval& ci) {
    const fit::PowerLawFit* f = key.rfind("mu_", 0) == 0    ? &r.friction
                                : key.rfind("phi_", 0) == 0 ? &r.porosity
                                                            : nullptr;
    if (f) {
      if (f->status != fit::FitStatus::converged) return false;
      ci = key.find("_qs") != std::string::npos ? f->offset_ci : key.back() == 'a' ? f->amplitude_ci : f->exponent_ci;
      return true;
    }
    if (key == "c_N") {
      ci = r.c_N.ci;
      return r.c_N.status == fit::FitStatus::converged;
    }
    ci = {b.excess - 1.96 * b.excess_err, b.excess + 1.96 * b.excess_err};
    return b.runs_below > 1;
  };
  for (const PaperValue& v : paper_values) {
    fit::Interval ci;
    if (!gouge_interval(v.key, ci)) {
      t << v.key << " = { paper = " << v.value << ", verdict = \"not fitted\" }\n";
      continue;
    }
    const fit::PaperComparison c = fit::compare_with_paper(ci, v.value, v.half_width);
    t << v.key << " = { paper = " << v.value
      << ", paper_ci95 = " << interval_text({v.value - v.half_width, v.value + v.half_width}) << ", verdict = \""
      << c.verdict << "\", width_ratio = " << c.width_ratio << " }\n";
  }
}

void fit_section(std::ostream& t, const FitReport& r) {
  auto status = [](const fit::PowerLawFit& f) { return f.status == fit::FitStatus::converged ? f.chi2_dof : 0.0; };
  t << "\n[fit]\nruns = " << r.runs << "\nruns_rbc = " << r.runs_rbc << "\nruns_sbc = " << r.runs_sbc
    << "\nruns_skipped_not_steady = " << r.skipped
    << "\n# runs taken though transient (--include-transient): not steady by the steady-state test\n"
    << "runs_transient_included = " << r.transient_included
    << "\n# Eq. 5 over the RBC runs, Eq. 8 over RBC and SBC runs\n"
    << "points_friction = " << r.friction.points << "\npoints_porosity = " << r.porosity.points
    << "\nchi2_dof = " << status(r.friction) << "\nchi2_dof_porosity = " << status(r.porosity)
    << "\nmisfit_scale_friction = " << r.friction.misfit_scale
    << "\nmisfit_scale_porosity = " << r.porosity.misfit_scale
    << "\nbootstrap_resamples_friction = " << r.friction.bootstrap_resamples
    << "\nbootstrap_resamples_porosity = " << r.porosity.bootstrap_resamples << "\nchi2_dof_c_N = " << r.c_N.chi2_dof
    << "\npoints_c_N = " << r.c_N.points << "\ninertial_number_range = [" << r.inertial_min << ", " << r.inertial_max
    << "]\n"
    << "friction_status = \"" << fit::to_string(r.friction.status) << "\"\nporosity_status = \""
    << fit::to_string(r.porosity.status) << "\"\nc_N_status = \"" << fit::to_string(r.c_N.status) << "\"\n";
  t << "# sample-to-sample scatter from replicate runs (one physical scene, another seed), added in quadrature to "
       "every run's error\nreplicate_groups = "
    << r.friction_scatter.groups << "\nreplicate_runs = " << r.friction_scatter.runs
    << "\nsample_scatter_friction = " << r.friction_scatter.sigma
    << "\nreplicate_groups_porosity = " << r.porosity_scatter.groups
    << "\nsample_scatter_porosity = " << r.porosity_scatter.sigma << "\n";
}

void tails_section(std::ostream& t, const FitReport& r) {
  t << "# boundary tails, each fitted with its bulk level (no cut on the length)\ntails = " << r.tail_count
    << "\ntails_resolved = " << r.tails_resolved << "\ntail_scaling_status = \"" << fit::to_string(r.tails.status)
    << "\"\n";
  // Every fitted tail (each run's bottom then top wall, in the order of the inputs).
  auto list = [&](const char* key, auto value) {
    t << key << " = [";
    for (std::size_t k = 0; k < r.tail_length.size(); ++k) t << (k ? ", " : "") << value(k);
    t << "]\n";
  };
  list("tail_friction", [&](std::size_t k) { return r.tail_friction[k]; });
  list("tail_length", [&](std::size_t k) { return r.tail_length[k]; });
  list("tail_length_err", [&](std::size_t k) { return r.tail_length_err[k]; });
  list("tail_resolved", [&](std::size_t k) { return r.tail_resolved[k] ? "true" : "false"; });
  if (r.tails.status != fit::FitStatus::converged) return;
  t << "tail_exponent = " << r.tails.alpha << "\ntail_exponent_err = " << r.tails.alpha_err
    << "\ntail_amplitude = " << r.tails.prefactor << "\ntail_friction_excess_range = [" << r.tails.excess_min << ", "
    << r.tails.excess_max << "]\ntail_exponent_verdict = \"" << (r.tails.resolved ? "resolved" : "not resolved")
    << "\"\n";
  if (r.tails_at_kk.status == fit::FitStatus::converged)
    t << "tail_amplitude_kk = " << r.tails_at_kk.prefactor
      << "\ntail_amplitude_kk_err = " << r.tails_at_kk.prefactor_err << "\n";
}

/// Porosity inside - outside fast zones (Sect. 6): runs below the limit, and the two controls.
void band_section(std::ostream& t, const FitReport& r) {
  const fit::BandPorosity& b = r.band;
  t << "band_inertial_limit = " << r.band_inertial_limit << "\nband_runs_below = " << b.runs_below
    << "\nband_runs_above = " << b.runs_above << "\nporosity_difference_below = " << b.excess
    << "\nporosity_difference_below_err = " << b.excess_err << "\nporosity_difference_above = " << b.control
    << "\nporosity_difference_above_err = " << b.control_err << "\nband_runs_without_bands = " << b.runs_without_bands
    << "\nporosity_difference_without_bands = " << b.unbanded
    << "\nporosity_difference_without_bands_err = " << b.unbanded_err
    << "\ncritical_inertial_number = " << b.critical_inertial_number << "\ncritical_inertial_number_ci95 = ["
    << b.critical_inertial_ci.low << ", " << b.critical_inertial_ci.high << "]\n"
    << "# band_signature: the difference below the limit exceeds the one above by > 2 standard errors\n"
    << "band_signature = " << (b.band_signature ? "true" : "false") << "\n";
}

/// The NGF parameters the tails give, from >= 3 tails. The free exponent is used only when the
/// tails resolve it (ScalingFit::resolved, within the model's (0, 2]); otherwise A is the one
/// matching the tails at Kamrin-Koval's alpha = 1/2, so that `--laws` never receives a value the
/// model refuses or a scaling the data do not support.
void model_section(std::ostream& t, const FitReport& r) {
  if (r.tail_count < 3 || !(r.wall_fluidity_ratio > 0)) return;
  const bool resolved =
      r.tails.status == fit::FitStatus::converged && r.tails.resolved && r.tails.alpha > 0 && r.tails.alpha <= 2;
  const bool kk = !resolved && r.tails_at_kk.status == fit::FitStatus::converged;
  t << "\n# NGF from the DEM's boundary tails (" << r.tail_count << " tails): xi = A d (mu - mu_qs)^-alpha, "
    << (resolved ? "alpha fitted"
        : kk     ? "alpha = 1/2 (the tails do not resolve it)"
                 : "A and alpha not fitted")
    << "; g_w = ratio g_loc(mu) from the " << r.tails_resolved << " resolved tails\n[model]\n";
  if (resolved)
    t << "nonlocal_amplitude = " << r.tails.prefactor << "\nnonlocal_exponent = " << r.tails.alpha << "\n";
  else if (kk)
    t << "nonlocal_amplitude = " << r.tails_at_kk.prefactor << "\nnonlocal_exponent = 0.5\n";
  t << "wall_fluidity_ratio = " << r.wall_fluidity_ratio << "\nwall_fluidity_ratio_err = " << r.wall_fluidity_ratio_err
    << "\n";
}

}  // namespace

std::string fit_file_text(const FitReport& r) {
  std::ostringstream t;
  t.precision(8);
  t << "# gouge fit: laws fitted to " << r.runs << " steady DEM runs (" << r.runs_rbc << " RBC, " << r.runs_sbc
    << " SBC); 95% intervals\n";
  laws_section(t, r);
  paper_section(t, r);
  fit_section(t, r);
  tails_section(t, r);
  band_section(t, r);
  model_section(t, r);
  return t.str();
}

int run_fit(const FitOptions& o) {
  if (o.model == "ngf") return run_fit_ngf(o);
  if (o.model != "laws") throw std::invalid_argument("--model = " + o.model + ": allowed laws or ngf");
  const FitReport r = fit_runs(o);
  io::write_file_atomically(o.output, fit_file_text(r));
  std::printf("fit %s: runs=%zu (%zu RBC, %zu SBC; %zu not steady, skipped", o.output.c_str(), r.runs, r.runs_rbc,
              r.runs_sbc, r.skipped);
  if (r.transient_included > 0) std::printf("; %zu transient taken", r.transient_included);
  std::printf(") mu: %s", fit::to_string(r.friction.status));
  if (r.friction.status == fit::FitStatus::converged)
    std::printf(" mu_qs=%.4f a=%.3f b=%.3f chi2/dof=%.2f (intervals x%.2f)", r.friction.offset, r.friction.amplitude,
                r.friction.exponent, r.friction.chi2_dof, r.friction.misfit_scale);
  else
    std::printf(" (%s)", r.friction.message.c_str());
  if (r.friction_scatter.groups > 0)
    std::printf(" (sample scatter %.4f from %zu replicate groups)", r.friction_scatter.sigma,
                r.friction_scatter.groups);
  std::printf("; phi: %s", fit::to_string(r.porosity.status));
  if (r.porosity.status == fit::FitStatus::converged)
    std::printf(" phi_qs=%.5f a=%.3f b=%.3f chi2/dof=%.2f (intervals x%.2f)", r.porosity.offset, r.porosity.amplitude,
                r.porosity.exponent, r.porosity.chi2_dof, r.porosity.misfit_scale);
  else
    std::printf(" (%s)", r.porosity.message.c_str());
  if (r.c_N.status == fit::FitStatus::converged) std::printf("; c_N=%.3f", r.c_N.value);
  if (r.tails.status == fit::FitStatus::converged)
    std::printf(
        "; tails (%zu, %zu resolved, mu-mu_qs %.3g..%.3g): alpha=%.2f+-%.2f (%s) A=%.3g (A=%.3g+-%.2g at "
        "alpha 1/2) g_w/g_loc=%.2f+-%.2f",
        r.tail_count, r.tails_resolved, r.tails.excess_min, r.tails.excess_max, r.tails.alpha, r.tails.alpha_err,
        r.tails.resolved ? "resolved" : "not resolved", r.tails.prefactor, r.tails_at_kk.prefactor,
        r.tails_at_kk.prefactor_err, r.wall_fluidity_ratio, r.wall_fluidity_ratio_err);
  if (r.band.runs_below > 0)
    std::printf(
        "; phi_in-phi_out %.4f+-%.4f (%zu runs I<%.3g) vs %.4f+-%.4f (%zu above), %.4f+-%.4f (%zu without bands): "
        "I_c=%.3g, %s",
        r.band.excess, r.band.excess_err, r.band.runs_below, r.band_inertial_limit, r.band.control, r.band.control_err,
        r.band.runs_above, r.band.unbanded, r.band.unbanded_err, r.band.runs_without_bands,
        r.band.critical_inertial_number, r.band.band_signature ? "a band signature" : "no band signature");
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

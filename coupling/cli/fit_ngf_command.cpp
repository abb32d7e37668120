#include "coupling/cli/fit_ngf_command.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "coupling/analysis/fitting.hpp"
#include "coupling/analysis/ngf_fit.hpp"
#include "coupling/io/atomic_file.hpp"
#include "coupling/io/result_reader.hpp"

namespace gouge {

namespace {

fit::ProfileRun profile_run(const ResultFile& r) {
  fit::ProfileRun p;
  p.name = r.path;
  p.rate_controlled = r.scene.dem.loading.mode == dem::LoadingMode::rate;
  p.thickness = r.get("thickness");
  p.normal_stress = r.get("normal_stress");
  p.wall_velocity = r.get("wall_velocity");
  p.friction = r.get("friction");
  p.friction_err = r.has("friction_err") ? r.get("friction_err") : 0.0;
  p.inertial_number = r.get("inertial_number");
  // Files from before the inertial number's error was stored: 5%.
  p.inertial_number_err = r.has("inertial_number_err") ? r.get("inertial_number_err") : 0.05 * p.inertial_number;
  p.y = r.y;
  p.velocity = r.velocity_x;
  p.velocity_err = r.velocity_x_err;
  p.shear_rate = r.shear_rate;
  p.shear_rate_err = fit::shear_rate_errors(r.y, r.velocity_x_err);
  return p;
}

std::string interval(double low, double high) {
  std::ostringstream s;
  s.precision(6);
  s << "[" << low << ", " << high << "]";
  return s.str();
}

std::string fit_file(const fit::NgfFit& f, const continuum::Laws& laws, const FitOptions& o) {
  std::ostringstream t;
  t.precision(8);
  t << "# gouge fit --model ngf over " << f.runs << " DEM runs: Kamrin-Koval NGF fitted to their velocity and\n"
    << "# shear-rate profiles and mu (RBC) / I (SBC); 95% intervals: _ci95 from the Jacobian scaled by\n"
    << "# sqrt(chi2/dof) when > 1 (the one to quote), _ci95_stated from the stated errors alone,\n"
    << "# _ci95_bootstrap from refits to runs drawn with replacement.\n";
  t << "[laws]\nmu_qs = " << laws.friction.mu_qs << "\nmu_a = " << laws.friction.a << "\nmu_b = " << laws.friction.b
    << "\nphi_qs = " << laws.dilatancy.phi_qs << "\nphi_a = " << laws.dilatancy.a << "\nphi_b = " << laws.dilatancy.b
    << "\nc_N = " << laws.c_N << "\ncritical_porosity_excess = " << laws.critical_porosity_excess << "\n";
  t << "\n[model]\nkind = \"ngf\"\nform = \"kamrin_koval\"\n";
  for (const fit::NgfParameter& a : f.parameters) {
    t << a.key << " = " << a.value << "\n"
      << a.key << "_ci95 = " << interval(a.low, a.high) << "\n"
      << a.key << "_ci95_stated = " << interval(a.low_stated, a.high_stated) << "\n";
    if (f.bootstrap_resamples > 1)
      t << a.key << "_ci95_bootstrap = " << interval(a.low_bootstrap, a.high_bootstrap) << "\n";
  }
  t << "\n[fit]\nruns = " << f.runs << "\npoints = " << f.points << "\nchi2_dof = " << f.chi2_dof
    << "\n# the shear-rate profile (the DEM's differences of the velocity), compared at the fit, not fitted\n"
    << "shear_rate_chi2_dof = " << f.shear_rate_chi2_dof << "\nsolves = " << f.solves
    << "\ncpu_seconds = " << f.cpu_seconds << "\nbootstrap_resamples = " << f.bootstrap_resamples << "\ninputs = [";
  for (std::size_t k = 0; k < o.inputs.size(); ++k) t << (k ? ", " : "") << "\"" << o.inputs[k] << "\"";
  t << "]\n";
  return t.str();
}

}  // namespace

int run_fit_ngf(const FitOptions& o) {
  if (o.inputs.empty()) throw std::invalid_argument("gouge fit: no result files given (the fit set is empty)");
  if (o.bootstrap < 0 || o.bootstrap > 100000)
    throw std::invalid_argument("--bootstrap = " + std::to_string(o.bootstrap) + ": allowed range [0, 100000]");
  std::vector<fit::ProfileRun> runs;
  continuum::Laws laws;
  continuum::ModelSpec base;
  std::size_t skipped = 0;
  for (const ResultFile& r : read_steady_dem_runs(o.inputs, skipped)) {
    if (runs.empty()) laws = r.scene.laws, base = r.scene.model;
    runs.push_back(profile_run(r));
  }
  if (runs.empty()) {
    std::fprintf(stderr, "gouge fit: no steady run among the %zu given\n", o.inputs.size());
    return 1;
  }
  fit::NgfFitOptions options;
  options.bootstrap = o.bootstrap;
  const fit::NgfFit f = fit::fit_ngf(runs, laws, base, options);
  std::printf("fit --model ngf over %zu steady runs (%zu points): ", f.runs, f.points);
  if (!f.ok) {
    std::printf("not fitted\n");
    std::fprintf(stderr, "gouge fit: %s\n", f.message.c_str());
    return 1;
  }
  for (const fit::NgfParameter& a : f.parameters)
    std::printf("%s = %.4g [%.4g, %.4g]  ", a.key.c_str(), a.value, a.low, a.high);
  std::printf(
      "chi2/dof = %.3g (shear rate %.3g, not fitted); cost %ld continuum solves, %.3g CPU s (%d bootstrap refits)\n",
      f.chi2_dof, f.shear_rate_chi2_dof, f.solves, f.cpu_seconds, f.bootstrap_resamples);
  io::write_file_atomically(o.output, fit_file(f, laws, o));
  std::printf("fit file: %s\n", o.output.c_str());
  return 0;
}

}  // namespace gouge

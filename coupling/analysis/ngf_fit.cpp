#include "coupling/analysis/ngf_fit.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <random>

#include "continuum/column.hpp"
#include "continuum/steady_solver.hpp"

namespace gouge::fit {

namespace {

using continuum::ModelSpec;

double thread_cpu() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Linear interpolation of (x, f) at `at`, with the end points (0, f0) and (x_end, f_end)
/// beyond the first and last nodes.
double interpolate(const std::vector<double>& x, const std::vector<double>& f, double at, double f0, double x_end,
                   double f_end) {
  if (x.empty()) return 0.0;
  if (at <= x.front()) {
    const double s = x.front() > 0 ? std::clamp(at / x.front(), 0.0, 1.0) : 1.0;
    return f0 + s * (f.front() - f0);
  }
  if (at >= x.back()) {
    const double span = x_end - x.back();
    const double s = span > 0 ? std::clamp((at - x.back()) / span, 0.0, 1.0) : 0.0;
    return f.back() + s * (f_end - f.back());
  }
  const auto hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double s = (at - x[hi - 1]) / (x[hi] - x[hi - 1]);
  return f[hi - 1] + s * (f[hi] - f[hi - 1]);
}

/// The fit's parameters in their fitted form: ln A, ln r_bottom, ln r_top [, alpha].
ModelSpec model_at(const ModelSpec& base, const double* q, bool with_exponent, int cells) {
  ModelSpec m = base;
  m.kind = continuum::ModelKind::ngf;
  m.form = continuum::FluidityForm::kamrin_koval;
  m.cells = cells;
  m.nonlocal_amplitude = std::exp(q[0]);
  m.bottom = m.top = continuum::WallCondition{};
  m.bottom.kind = m.top.kind = continuum::WallKind::dirichlet;
  m.bottom.fluidity_ratio = std::exp(q[1]);
  m.top.fluidity_ratio = std::exp(q[2]);
  if (with_exponent) m.nonlocal_exponent = q[3];
  return m;
}

struct Problem {
  const std::vector<ProfileRun>* runs;
  std::vector<std::size_t> picked;  ///< the runs in this fit (a bootstrap draws with replacement)
  const continuum::Laws* laws;
  const ModelSpec* base;
  const NgfFitOptions* options;
  long solves = 0;
};

std::size_t residual_count(const Problem& p) {
  std::size_t m = 0;
  for (std::size_t k : p.picked) m += (*p.runs)[k].y.size() + 1;
  return m;
}

/// The DEM's shear rate from slab velocities: central differences, one-sided at the ends
/// (dem/run_summary.cpp).
std::vector<double> differenced(const std::vector<double>& y, const std::vector<double>& v) {
  std::vector<double> out(y.size(), 0.0);
  for (std::size_t k = 0; k < y.size(); ++k) {
    const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == y.size() ? k : k + 1;
    if (hi > lo) out[k] = (v[hi] - v[lo]) / (y[hi] - y[lo]);
  }
  return out;
}

int residuals(const gsl_vector* q, void* user, gsl_vector* f) {
  auto& p = *static_cast<Problem*>(user);
  const ModelSpec model = model_at(*p.base, q->data, p.options->fit_exponent, p.options->cells);
  std::size_t at = 0;
  for (std::size_t k : p.picked) {
    const ProfileRun& r = (*p.runs)[k];
    const NgfPrediction pr = predict_ngf(r, *p.laws, model);
    ++p.solves;
    const std::size_t n = r.y.size();
    for (std::size_t i = 0; i < n; ++i) {
      const double v_err = std::max(r.velocity_err[i], 1e-3 * std::abs(r.wall_velocity));
      // A failed solve: residuals far above any fitted state's, so the trust region steps back.
      gsl_vector_set(f, at + i, pr.ok ? (pr.velocity[i] - r.velocity[i]) / v_err : 1e3);
    }
    double scalar = 1e3;
    if (pr.ok && r.rate_controlled)
      scalar = (pr.friction - r.friction) / std::max(r.friction_err, 1e-4);
    else if (pr.ok)
      scalar = (pr.inertial_number - r.inertial_number) /
               std::max(r.inertial_number_err, 5e-3 * std::abs(r.inertial_number));
    gsl_vector_set(f, at + n, scalar);
    at += n + 1;
  }
  return GSL_SUCCESS;
}

struct Solution {
  bool converged = false;
  std::string message;
  std::vector<double> q, sigma;  ///< fitted values (ln A, ...) and their stated standard errors
  double chi2_dof = 0;
  std::size_t points = 0;
};

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};

Solution least_squares(Problem& p, const std::vector<double>& start) {
  Solution s;
  const std::size_t np = start.size(), m = residual_count(p);
  s.points = m;
  if (m <= np) {
    s.message = "the runs give " + std::to_string(m) + " residuals for " + std::to_string(np) + " parameters";
    return s;
  }
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residuals;
  fdf.df = nullptr;  // forward differences (GSL), step h_df below
  fdf.fvv = nullptr;
  fdf.n = m;
  fdf.p = np;
  fdf.params = &p;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.h_df = 1e-6;  // the solves are converged to 1e-10: a relative step of 1e-6 is far above their noise
  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, m, np));
  gsl_vector* q0 = gsl_vector_alloc(np);
  for (std::size_t k = 0; k < np; ++k) gsl_vector_set(q0, k, start[k]);
  gsl_multifit_nlinear_init(q0, &fdf, w.get());
  gsl_vector_free(q0);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(100, 1e-8, 1e-8, 1e-10, nullptr, nullptr, &info, w.get());
  const gsl_vector* q = gsl_multifit_nlinear_position(w.get());
  s.q.assign(q->data, q->data + np);
  double chi2 = 0;
  gsl_blas_ddot(gsl_multifit_nlinear_residual(w.get()), gsl_multifit_nlinear_residual(w.get()), &chi2);
  s.chi2_dof = chi2 / static_cast<double>(m - np);
  if (status != GSL_SUCCESS) {
    s.message = std::string("GSL nonlinear least squares did not converge: ") + gsl_strerror(status);
    return s;
  }
  gsl_matrix* cov = gsl_matrix_alloc(np, np);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w.get()), 1e-12, cov);
  s.sigma.resize(np);
  for (std::size_t k = 0; k < np; ++k) s.sigma[k] = std::sqrt(gsl_matrix_get(cov, k, k));
  gsl_matrix_free(cov);
  s.converged = true;
  return s;
}

}  // namespace

NgfPrediction predict_ngf(const ProfileRun& run, const continuum::Laws& laws, const ModelSpec& model) {
  NgfPrediction out;
  const continuum::Column c = continuum::make_column(laws, model, run.normal_stress, run.thickness);
  continuum::SteadyOutputs none;
  none.porosity = none.branches = false;
  const continuum::SteadyProfile p = run.rate_controlled
                                         ? continuum::solve_steady_rate(c, run.wall_velocity, model, none)
                                         : continuum::solve_steady_stress(c, run.friction, model, nullptr, none);
  if (p.status != continuum::SolveStatus::converged) return out;
  out.friction = p.friction;
  out.inertial_number = p.inertial_number;
  for (double y : run.y) out.velocity.push_back(interpolate(p.y, p.velocity, y, 0.0, p.thickness, p.wall_velocity));
  out.shear_rate = differenced(run.y, out.velocity);
  out.ok = true;
  return out;
}

NgfFit fit_ngf(const std::vector<ProfileRun>& runs, const continuum::Laws& laws, const ModelSpec& base,
               const NgfFitOptions& options) {
  NgfFit out;
  const double cpu0 = thread_cpu();
  out.runs = runs.size();
  if (runs.empty()) {
    out.message = "no runs to fit";
    return out;
  }
  for (const ProfileRun& r : runs)
    if (r.y.size() < 3 || r.velocity.size() != r.y.size() || r.velocity_err.size() != r.y.size() ||
        r.shear_rate.size() != r.y.size() || r.shear_rate_err.size() != r.y.size() || !(r.thickness > 0) ||
        !(r.normal_stress > 0) || (r.rate_controlled && !(r.wall_velocity > 0))) {
      out.message = r.name + ": no usable profile (at least 3 slabs with errors, H, N and a wall velocity needed)";
      return out;
    }
  Problem p{&runs, {}, &laws, &base, &options};
  for (std::size_t k = 0; k < runs.size(); ++k) p.picked.push_back(k);
  std::vector<double> start = {std::log(base.nonlocal_amplitude), 0.0, 0.0};  // r = 1: g_w = g_loc
  if (options.fit_exponent) start.push_back(base.nonlocal_exponent);
  const Solution best = least_squares(p, start);
  out.points = best.points;
  out.chi2_dof = best.chi2_dof;
  if (!best.converged) {
    out.message = best.message;
    out.solves = p.solves;
    out.cpu_seconds = thread_cpu() - cpu0;
    return out;
  }
  const char* keys[4] = {"nonlocal_amplitude", "wall_fluidity_ratio_bottom", "wall_fluidity_ratio_top",
                         "nonlocal_exponent"};
  const double dof = static_cast<double>(best.points - best.q.size());
  const double t95 = gsl_cdf_tdist_Pinv(0.975, dof), scale = std::sqrt(std::max(1.0, best.chi2_dof));
  for (std::size_t k = 0; k < best.q.size(); ++k) {
    NgfParameter a;
    a.key = keys[k];
    const bool logarithmic = k < 3;
    auto map = [&](double x) { return logarithmic ? std::exp(x) : x; };
    a.value = map(best.q[k]);
    a.low = map(best.q[k] - t95 * scale * best.sigma[k]);
    a.high = map(best.q[k] + t95 * scale * best.sigma[k]);
    a.low_stated = map(best.q[k] - t95 * best.sigma[k]);
    a.high_stated = map(best.q[k] + t95 * best.sigma[k]);
    out.parameters.push_back(a);
  }
  // Resolution: an interval spanning more than a factor `resolution` (or not finite) says the
  // runs do not determine that parameter.
  for (std::size_t k = 0; k < out.parameters.size(); ++k) {
    const NgfParameter& a = out.parameters[k];
    const double span = k < 3 ? a.high / a.low : std::exp(a.high - a.low);
    if (!std::isfinite(span) || span > options.resolution) {
      char why[400];
      std::snprintf(why, sizeof why,
                    "the runs do not resolve %s: its 95%% interval [%.3g, %.3g] spans a factor %.3g (allowed %.3g); "
                    "fit it with runs whose profiles depend on it (several I, both walls' tails) or fix it",
                    a.key.c_str(), a.low, a.high, span, options.resolution);
      out.message = why;
      out.solves = p.solves;
      out.cpu_seconds = thread_cpu() - cpu0;
      return out;
    }
  }
  {  // the shear-rate profile at the fit: compared, not fitted
    const ModelSpec model = model_at(base, best.q.data(), options.fit_exponent, options.cells);
    double chi2 = 0.0;
    std::size_t count = 0;
    for (const ProfileRun& r : runs) {
      const NgfPrediction pr = predict_ngf(r, laws, model);
      ++p.solves;
      if (!pr.ok) continue;
      const double floor = 1e-3 * std::abs(r.wall_velocity) / r.thickness;
      for (std::size_t i = 0; i < r.y.size(); ++i, ++count) {
        const double z = (pr.shear_rate[i] - r.shear_rate[i]) / std::max(r.shear_rate_err[i], floor);
        chi2 += z * z;
      }
    }
    out.shear_rate_chi2_dof = count ? chi2 / static_cast<double>(count) : 0.0;
  }
  if (options.bootstrap > 0 && runs.size() > 1) {
    std::mt19937_64 rng(options.seed);
    std::uniform_int_distribution<std::size_t> draw(0, runs.size() - 1);
    std::vector<std::vector<double>> samples(best.q.size());
    for (int b = 0; b < options.bootstrap; ++b) {
      Problem resample{&runs, {}, &laws, &base, &options};
      for (std::size_t k = 0; k < runs.size(); ++k) resample.picked.push_back(draw(rng));
      const Solution s = least_squares(resample, best.q);
      p.solves += resample.solves;
      if (!s.converged) continue;
      for (std::size_t k = 0; k < s.q.size(); ++k) samples[k].push_back(k < 3 ? std::exp(s.q[k]) : s.q[k]);
      ++out.bootstrap_resamples;
    }
    for (std::size_t k = 0; k < samples.size() && out.bootstrap_resamples > 1; ++k) {
      std::vector<double>& v = samples[k];
      std::sort(v.begin(), v.end());
      const auto at = [&](double f) { return v[static_cast<std::size_t>(std::lround(f * (v.size() - 1)))]; };
      out.parameters[k].low_bootstrap = at(0.025);
      out.parameters[k].high_bootstrap = at(0.975);
    }
  }
  out.ok = true;
  out.solves = p.solves;
  out.cpu_seconds = thread_cpu() - cpu0;
  return out;
}

}  // namespace gouge::fit

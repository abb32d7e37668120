#include "coupling/analysis/fitting.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <random>

namespace gouge::fit {

const char* to_string(FitStatus status) {
  switch (status) {
    case FitStatus::converged:
      return "converged";
    case FitStatus::not_converged:
      return "not_converged";
    case FitStatus::too_few_points:
      return "too_few_points";
  }
  return "?";
}

namespace {

/// A model y(x; p) of three parameters with its gradient in p.
using Model3 = std::function<double(double x, const std::array<double, 3>& p, std::array<double, 3>& gradient)>;

struct Data {
  const std::vector<double>& x;
  const std::vector<double>& y;
  const std::vector<double>& sigma;
  const Model3& model;
};

std::array<double, 3> parameters(const gsl_vector* p) {
  return {gsl_vector_get(p, 0), gsl_vector_get(p, 1), gsl_vector_get(p, 2)};
}

int residuals(const gsl_vector* p, void* user, gsl_vector* f) {
  const auto* d = static_cast<const Data*>(user);
  const auto q = parameters(p);
  std::array<double, 3> gradient{};
  for (std::size_t k = 0; k < d->x.size(); ++k)
    gsl_vector_set(f, k, (d->model(d->x[k], q, gradient) - d->y[k]) / d->sigma[k]);
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* p, void* user, gsl_matrix* J) {
  const auto* d = static_cast<const Data*>(user);
  const auto q = parameters(p);
  std::array<double, 3> gradient{};
  for (std::size_t k = 0; k < d->x.size(); ++k) {
    d->model(d->x[k], q, gradient);
    for (std::size_t c = 0; c < 3; ++c) gsl_matrix_set(J, k, c, gradient[c] / d->sigma[k]);
  }
  return GSL_SUCCESS;
}

struct WorkspaceDeleter {
  void operator()(gsl_multifit_nlinear_workspace* w) const { gsl_multifit_nlinear_free(w); }
};
struct VectorDeleter {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};
struct MatrixDeleter {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};

/// A weighted three-parameter least-squares fit (GSL trust region): parameters, their
/// covariance from the stated errors, chi2/dof and the two-sided 95% t quantile.
struct Fit3 {
  bool converged = false;
  std::string message;
  std::array<double, 3> p{};
  std::array<double, 9> covariance{};
  double chi2_dof = 0, t95 = 0;
  double stated_half(std::size_t k) const { return t95 * std::sqrt(covariance[4 * k]); }
  double misfit_scale() const { return std::sqrt(std::max(1.0, chi2_dof)); }
};

Fit3 least_squares(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
                   const std::array<double, 3>& start, const Model3& model) {
  Fit3 out;
  Data data{x, y, sigma, model};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.fvv = nullptr;
  fdf.n = x.size();
  fdf.p = 3;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  std::unique_ptr<gsl_multifit_nlinear_workspace, WorkspaceDeleter> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, x.size(), 3));
  std::unique_ptr<gsl_vector, VectorDeleter> p0(gsl_vector_alloc(3));
  for (std::size_t k = 0; k < 3; ++k) gsl_vector_set(p0.get(), k, start[k]);
  gsl_multifit_nlinear_init(p0.get(), &fdf, w.get());
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-10, nullptr, nullptr, &info, w.get());
  out.p = parameters(gsl_multifit_nlinear_position(w.get()));
  double chi2 = 0;
  gsl_blas_ddot(gsl_multifit_nlinear_residual(w.get()), gsl_multifit_nlinear_residual(w.get()), &chi2);
  const double dof = static_cast<double>(x.size() - 3);
  out.chi2_dof = chi2 / dof;
  if (status != GSL_SUCCESS || !std::isfinite(out.p[0] + out.p[1] + out.p[2])) {
    out.message = std::string("GSL nonlinear least squares did not converge: ") + gsl_strerror(status);
    return out;
  }
  std::unique_ptr<gsl_matrix, MatrixDeleter> cov(gsl_matrix_alloc(3, 3));
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w.get()), 0.0, cov.get());
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c) out.covariance[3 * r + c] = gsl_matrix_get(cov.get(), r, c);
  out.t95 = gsl_cdf_tdist_Pinv(0.975, dof);
  out.converged = true;
  return out;
}

}  // namespace

PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
                          double c0, double a0, double b0) {
  PowerLawFit out;
  out.points = x.size();
  if (x.size() < 4) {
    out.message = "a 3-parameter fit needs at least 4 points, got " + std::to_string(x.size());
    return out;
  }
  for (std::size_t k = 0; k < x.size(); ++k)
    if (!(x[k] > 0) || !(sigma[k] > 0) || !std::isfinite(y[k])) {
      out.message = "point " + std::to_string(k) + ": need x > 0, sigma > 0 and finite y";
      return out;
    }
  const Model3 power = [](double xv, const std::array<double, 3>& p, std::array<double, 3>& g) {
    const double xb = std::pow(xv, p[2]);
    g = {1.0, xb, p[1] * xb * std::log(xv)};
    return p[0] + p[1] * xb;
  };
  const Fit3 f = least_squares(x, y, sigma, {c0, a0, b0}, power);
  out.offset = f.p[0];
  out.amplitude = f.p[1];
  out.exponent = f.p[2];
  out.chi2_dof = f.chi2_dof;
  if (!f.converged) {
    out.status = FitStatus::not_converged;
    out.message = f.message;
    return out;
  }
  // Intervals from the stated errors, and scaled by the misfit when the data scatter more than
  // their errors say.
  out.misfit_scale = f.misfit_scale();
  auto ci = [&](std::size_t k, double scale) {
    const double half = scale * f.stated_half(k);
    return Interval{f.p[k] - half, f.p[k] + half};
  };
  out.offset_ci_stated = ci(0, 1.0);
  out.amplitude_ci_stated = ci(1, 1.0);
  out.exponent_ci_stated = ci(2, 1.0);
  out.offset_ci = ci(0, out.misfit_scale);
  out.amplitude_ci = ci(1, out.misfit_scale);
  out.exponent_ci = ci(2, out.misfit_scale);
  out.status = FitStatus::converged;
  return out;
}

void bootstrap_over_groups(PowerLawFit& fit, const std::vector<double>& x, const std::vector<double>& y,
                           const std::vector<double>& sigma, const std::vector<std::size_t>& group, int resamples,
                           std::uint64_t seed) {
  if (fit.status != FitStatus::converged || resamples <= 0) return;
  std::map<std::size_t, std::vector<std::size_t>> members;
  for (std::size_t k = 0; k < x.size(); ++k) members[group[k]].push_back(k);
  std::vector<const std::vector<std::size_t>*> groups;
  for (const auto& [g, ks] : members) groups.push_back(&ks);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, groups.size() - 1);
  std::vector<double> cs, as, bs;
  for (int r = 0; r < resamples; ++r) {
    std::vector<double> xs, ys, ss;
    for (std::size_t q = 0; q < groups.size(); ++q)
      for (std::size_t k : *groups[pick(rng)]) {
        xs.push_back(x[k]);
        ys.push_back(y[k]);
        ss.push_back(sigma[k]);
      }
    const PowerLawFit f = fit_power_law(xs, ys, ss, fit.offset, fit.amplitude, fit.exponent);
    if (f.status != FitStatus::converged) continue;
    cs.push_back(f.offset);
    as.push_back(f.amplitude);
    bs.push_back(f.exponent);
  }
  fit.bootstrap_resamples = static_cast<int>(cs.size());
  if (cs.size() < 20) return;
  auto percentile = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) { return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))]; };
    return Interval{at(0.025), at(0.975)};
  };
  fit.offset_ci_bootstrap = percentile(cs);
  fit.amplitude_ci_bootstrap = percentile(as);
  fit.exponent_ci_bootstrap = percentile(bs);
}

PaperComparison compare_with_paper(Interval gouge, double paper_value, double paper_half_width) {
  PaperComparison c;
  const double paper_low = paper_value - paper_half_width, paper_high = paper_value + paper_half_width;
  c.width_ratio = paper_half_width > 0 ? (gouge.high - gouge.low) / (2.0 * paper_half_width) : 0.0;
  const bool overlap = gouge.low <= paper_high && paper_low <= gouge.high;
  c.verdict = !overlap ? "differs" : (c.width_ratio <= 3.0 ? "consistent" : "not decided");
  return c;
}

LinearFit fit_sbc_shift(const std::vector<double>& mu, const std::vector<double>& N, const std::vector<double>& I,
                        const std::vector<double>& I_err, double mu_qs, double a, double b, double exponent) {
  LinearFit out;
  // I - I0 = c_N * z with z = I0 N^k / (mu - mu_qs).
  double szz = 0, szr = 0;
  std::size_t used = 0;
  std::vector<double> z(mu.size()), r(mu.size());
  for (std::size_t k = 0; k < mu.size(); ++k) {
    if (!(mu[k] > mu_qs) || !(I_err[k] > 0)) continue;
    const double i0 = std::pow((mu[k] - mu_qs) / a, 1.0 / b);
    z[k] = i0 * std::pow(N[k], exponent) / (mu[k] - mu_qs);
    r[k] = I[k] - i0;
    const double w = 1.0 / (I_err[k] * I_err[k]);
    szz += w * z[k] * z[k];
    szr += w * z[k] * r[k];
    ++used;
  }
  if (used < 2 || szz <= 0) return out;
  out.value = szr / szz;
  double chi2 = 0;
  for (std::size_t k = 0; k < mu.size(); ++k)
    if (mu[k] > mu_qs && I_err[k] > 0) chi2 += std::pow((r[k] - out.value * z[k]) / I_err[k], 2);
  out.chi2_dof = chi2 / static_cast<double>(used - 1);
  out.points = used;
  const double half = gsl_cdf_tdist_Pinv(0.975, static_cast<double>(used - 1)) / std::sqrt(szz);
  const double scaled = half * std::sqrt(std::max(1.0, out.chi2_dof));
  out.ci_stated = {out.value - half, out.value + half};
  out.ci = {out.value - scaled, out.value + scaled};
  out.status = FitStatus::converged;
  return out;
}

TailFit fit_tail(const std::vector<double>& y, const std::vector<double>& rate, double H, int wall, double bulk,
                 double max_distance, double floor_fraction) {
  TailFit out;
  std::vector<double> d, logs;
  // Excess at the wall: the point nearest to it.
  std::size_t nearest = 0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double dist = wall == 0 ? y[k] : H - y[k];
    const double dn = wall == 0 ? y[nearest] : H - y[nearest];
    if (dist < dn) nearest = k;
  }
  const double wall_excess = rate[nearest] - bulk;
  if (!(std::abs(wall_excess) > 0)) return out;
  const double sign = wall_excess > 0 ? 1.0 : -1.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double dist = wall == 0 ? y[k] : H - y[k];
    const double excess = sign * (rate[k] - bulk);
    if (dist > max_distance || excess <= floor_fraction * std::abs(wall_excess)) continue;
    d.push_back(dist);
    logs.push_back(std::log(excess));
  }
  out.points = d.size();
  if (d.size() < 3) return out;
  const double n = static_cast<double>(d.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < d.size(); ++k) sx += d[k], sy += logs[k], sxx += d[k] * d[k], sxy += d[k] * logs[k];
  const double denom = n * sxx - sx * sx;
  const double slope = (n * sxy - sx * sy) / denom, intercept = (sy - slope * sx) / n;
  double ss = 0;
  for (std::size_t k = 0; k < d.size(); ++k) ss += std::pow(logs[k] - intercept - slope * d[k], 2);
  const double slope_err = std::sqrt(ss / (n - 2) * n / denom);
  if (!(slope < 0)) {
    out.status = FitStatus::not_converged;
    return out;
  }
  out.length = -1.0 / slope;
  out.length_err = slope_err / (slope * slope);
  out.amplitude = sign * std::exp(intercept);
  out.status = FitStatus::converged;
  return out;
}

BulkTailFit fit_tail_with_bulk(const std::vector<double>& y, const std::vector<double>& rate,
                               const std::vector<double>& rate_err, double H, int wall) {
  BulkTailFit out;
  std::vector<double> d, r, e;
  for (std::size_t k = 0; k < y.size() && k < rate.size(); ++k) {
    const double dist = wall == 0 ? y[k] : H - y[k];
    if (dist > 0.5 * H || !std::isfinite(rate[k])) continue;
    d.push_back(dist);
    r.push_back(rate[k]);
    e.push_back(k < rate_err.size() && rate_err[k] > 0 ? rate_err[k] : 1.0);
  }
  out.points = d.size();
  if (d.size() < 5) return out;
  // Unit weights when no errors were given: then chi2/dof scales the covariance to the scatter.
  if (rate_err.empty()) {
    double scale = 0;
    for (double v : r) scale = std::max(scale, std::abs(v));
    for (double& v : e) v = scale > 0 ? 0.01 * scale : 1.0;
  }
  const Model3 tail = [](double dist, const std::array<double, 3>& p, std::array<double, 3>& g) {
    const double length = std::exp(p[2]), decay = std::exp(-dist / length);
    g = {1.0, decay, p[1] * decay * dist / length};
    return p[0] + p[1] * decay;
  };
  const std::size_t nearest = static_cast<std::size_t>(std::min_element(d.begin(), d.end()) - d.begin());
  const double far = [&] {
    double sum = 0;
    int n = 0;
    for (std::size_t k = 0; k < d.size(); ++k)
      if (d[k] >= 0.25 * H) sum += r[k], ++n;
    return n ? sum / n : r.back();
  }();
  Fit3 best;
  for (double start_length : {1.5, 4.0, 10.0, 0.2 * H}) {
    const Fit3 f = least_squares(d, r, e, {far, r[nearest] - far, std::log(start_length)}, tail);
    if (f.converged && (!best.converged || f.chi2_dof < best.chi2_dof)) best = f;
  }
  if (!best.converged) {
    out.status = FitStatus::not_converged;
    return out;
  }
  const double scale = best.misfit_scale();
  out.bulk = best.p[0];
  out.bulk_err = scale * std::sqrt(best.covariance[0]);
  out.amplitude = best.p[1];
  out.length = std::exp(best.p[2]);
  out.length_err = scale * out.length * std::sqrt(best.covariance[8]);
  out.chi2_dof = best.chi2_dof;
  out.resolved = out.length < 0.25 * H && out.length_err < out.length;
  out.status = std::isfinite(out.length_err) ? FitStatus::converged : FitStatus::not_converged;
  return out;
}

std::vector<double> shear_rate_errors(const std::vector<double>& y, const std::vector<double>& e) {
  std::vector<double> out(std::min(y.size(), e.size()), 0.0);
  const std::size_t n = out.size();
  for (std::size_t k = 0; k < n && n > 1; ++k) {
    const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == n ? k : k + 1;
    out[k] = std::hypot(e[lo], e[hi]) / (y[hi] - y[lo]);
  }
  return out;
}

SampleScatter sample_scatter(const std::vector<double>& values, const std::vector<double>& errors,
                             const std::vector<std::size_t>& group) {
  std::map<std::size_t, std::vector<std::size_t>> members;
  for (std::size_t k = 0; k < values.size(); ++k) members[group[k]].push_back(k);
  SampleScatter out;
  double excess = 0, weight = 0;
  for (const auto& [g, ks] : members) {
    if (ks.size() < 2) continue;
    const double n = static_cast<double>(ks.size());
    double mean = 0, batch = 0;
    for (std::size_t k : ks) mean += values[k] / n, batch += errors[k] * errors[k] / n;
    double var = 0;
    for (std::size_t k : ks) var += (values[k] - mean) * (values[k] - mean) / (n - 1);
    excess += (n - 1) * (var - batch);
    weight += n - 1;
    ++out.groups;
    out.runs += ks.size();
  }
  if (weight > 0) out.sigma = std::sqrt(std::max(0.0, excess / weight));
  return out;
}

MeanError mean_with_error(const std::vector<double>& v) {
  MeanError m;
  if (v.empty()) return m;
  for (double x : v) m.mean += x;
  m.mean /= static_cast<double>(v.size());
  if (v.size() < 2) return m;
  double ss = 0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.error = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  return m;
}

double central_shear_rate(const std::vector<double>& y, const std::vector<double>& rate, double H) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < y.size(); ++k)
    if (std::abs(y[k] - 0.5 * H) <= 0.25 * H) sum += rate[k], ++n;
  return n ? sum / n : 0.0;
}

ScalingFit fit_tail_scaling(const std::vector<double>& mu, const std::vector<double>& length,
                            const std::vector<double>& length_err, double mu_qs) {
  ScalingFit out;
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  std::size_t used = 0;
  for (std::size_t k = 0; k < mu.size(); ++k) {
    if (!(mu[k] > mu_qs) || !(length[k] > 0)) continue;
    const double x = std::log(mu[k] - mu_qs), yv = std::log(length[k]);
    const double rel = length_err[k] > 0 ? length_err[k] / length[k] : 0.1;
    const double w = 1.0 / (rel * rel);
    sw += w, sx += w * x, sy += w * yv, sxx += w * x * x, sxy += w * x * yv;
    ++used;
  }
  if (used < 2) return out;
  const double denom = sw * sxx - sx * sx;
  const double slope = (sw * sxy - sx * sy) / denom, intercept = (sy - slope * sx) / sw;
  // Scatter beyond the tails' own errors widens the exponent's error by sqrt(chi2/dof).
  double chi2 = 0;
  for (std::size_t k = 0; k < mu.size(); ++k) {
    if (!(mu[k] > mu_qs) || !(length[k] > 0)) continue;
    const double rel = length_err[k] > 0 ? length_err[k] / length[k] : 0.1;
    chi2 += std::pow(std::log(length[k]) - intercept - slope * std::log(mu[k] - mu_qs), 2) / (rel * rel);
  }
  const double inflation = used > 2 ? std::max(1.0, chi2 / static_cast<double>(used - 2)) : 1.0;
  out.alpha = -slope;
  out.alpha_err = std::sqrt(inflation * sw / denom);
  out.prefactor = std::exp(intercept);
  out.points = used;
  out.excess_min = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < mu.size(); ++k)
    if (mu[k] > mu_qs && length[k] > 0) {
      out.excess_min = std::min(out.excess_min, mu[k] - mu_qs);
      out.excess_max = std::max(out.excess_max, mu[k] - mu_qs);
    }
  out.resolved = out.excess_max >= 3.0 * out.excess_min && out.alpha_err <= 0.25;
  out.status = FitStatus::converged;
  return out;
}

AmplitudeFit fit_tail_amplitude(const std::vector<double>& mu, const std::vector<double>& length,
                                const std::vector<double>& length_err, double mu_qs, double alpha) {
  AmplitudeFit out;
  std::vector<double> values, errors;
  for (std::size_t k = 0; k < mu.size(); ++k) {
    if (!(mu[k] > mu_qs) || !(length[k] > 0)) continue;
    const double factor = std::pow(mu[k] - mu_qs, alpha);
    values.push_back(length[k] * factor);
    errors.push_back((length_err[k] > 0 ? length_err[k] : 0.1 * length[k]) * factor);
  }
  if (values.empty()) return out;
  double sw = 0, swa = 0;
  for (std::size_t k = 0; k < values.size(); ++k)
    sw += 1.0 / (errors[k] * errors[k]), swa += values[k] / (errors[k] * errors[k]);
  out.prefactor = swa / sw;
  // Scatter beyond the stated errors widens the error by sqrt(chi2/dof), as for the exponent.
  double chi2 = 0;
  for (std::size_t k = 0; k < values.size(); ++k) chi2 += std::pow((values[k] - out.prefactor) / errors[k], 2);
  const double inflation = values.size() > 1 ? std::max(1.0, chi2 / static_cast<double>(values.size() - 1)) : 1.0;
  out.prefactor_err = std::sqrt(inflation / sw);
  out.status = FitStatus::converged;
  return out;
}

}  // namespace gouge::fit

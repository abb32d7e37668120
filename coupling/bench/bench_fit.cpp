// `gouge bench fit`: the NGF fit (gouge fit --model ngf) over 50 runs on one core. The runs are
// synthetic, made by gouge's continuum with known parameters (A = 1, wall fluidity ratios 0.5
// and 3) plus velocity noise of 0.5% of V, as the fit's tests make them: 40 RBC runs (I from
// 2e-3 to 6e-2, H = 48 and 96) and 10 SBC runs (mu 0.28 to 0.34), 0.5 d slabs every 2 d.
#include <cmath>
#include <cstdio>
#include <random>

#include "coupling/analysis/fitting.hpp"
#include "coupling/analysis/ngf_fit.hpp"
#include "coupling/bench/bench.hpp"

namespace gouge {

namespace {

fit::ProfileRun synthetic_run(bool rate, double drive, double H, std::mt19937_64& rng) {
  continuum::ModelSpec truth;
  truth.nonlocal_amplitude = 1.0;
  truth.bottom.fluidity_ratio = 0.5;
  truth.top.fluidity_ratio = 3.0;
  truth.cells = 192;
  fit::ProfileRun r;
  r.rate_controlled = rate;
  r.thickness = H;
  r.normal_stress = 1e-4;
  for (double y = 1.0; y < H; y += 2.0) r.y.push_back(y);
  if (rate)
    r.wall_velocity = drive;
  else
    r.friction = drive;
  const fit::NgfPrediction exact = fit::predict_ngf(r, continuum::Laws{}, truth);
  const double V = rate ? drive : std::max(exact.velocity.back() * H / r.y.back(), 1e-9);
  std::normal_distribution<double> unit(0.0, 1.0);
  r.velocity_err.assign(r.y.size(), 0.005 * V);
  r.shear_rate_err = fit::shear_rate_errors(r.y, r.velocity_err);
  for (std::size_t i = 0; i < r.y.size(); ++i) {
    r.velocity.push_back(exact.velocity[i] + r.velocity_err[i] * unit(rng));
    r.shear_rate.push_back(exact.shear_rate[i] + r.shear_rate_err[i] * unit(rng));
  }
  r.friction_err = 0.002;
  if (rate) r.friction = exact.friction + r.friction_err * unit(rng);
  r.wall_velocity = V;
  r.inertial_number_err = 0.02 * exact.inertial_number;
  r.inertial_number = exact.inertial_number + r.inertial_number_err * unit(rng);
  return r;
}

}  // namespace

int run_fit_bench(const BenchOptions& o) {
  std::mt19937_64 rng(2026);
  std::vector<fit::ProfileRun> runs;
  const int rbc = o.quick ? 8 : 40, sbc = o.quick ? 2 : 10;
  for (int k = 0; k < rbc; ++k)
    runs.push_back(synthetic_run(true, 2e-3 * std::pow(30.0, k / double(rbc - 1)), k % 2 ? 96.0 : 48.0, rng));
  for (int k = 0; k < sbc; ++k) runs.push_back(synthetic_run(false, 0.28 + 0.06 * k / double(sbc - 1), 48.0, rng));
  std::printf(
      "gouge bench fit: NGF (A, wall fluidity ratios) fitted to %zu synthetic runs (%d RBC, %d SBC), one "
      "core, CPU time of the fit\n",
      runs.size(), rbc, sbc);
  std::printf("%-22s %8s %10s %12s %12s %14s\n", "", "points", "solves", "CPU s", "us/solve", "A (truth 1)");
  for (int bootstrap : {0, o.quick ? 5 : 50}) {
    fit::NgfFitOptions options;
    options.bootstrap = bootstrap;
    const fit::NgfFit f = fit::fit_ngf(runs, continuum::Laws{}, continuum::ModelSpec{}, options);
    if (!f.ok) {
      std::printf("fit failed: %s\n", f.message.c_str());
      return 1;
    }
    char label[40];
    std::snprintf(label, sizeof label, "bootstrap %d", bootstrap);
    std::printf("%-22s %8zu %10ld %12.3f %12.1f %14.4f\n", label, f.points, f.solves, f.cpu_seconds,
                1e6 * f.cpu_seconds / static_cast<double>(f.solves), f.parameters[0].value);
  }
  std::printf("target: the fit of 50 runs (no bootstrap) under 10 s on one core\n");
  return 0;
}

}  // namespace gouge

// The NGF fit recovers known parameters: synthetic "DEM" runs made from gouge's own continuum
// with known A and wall fluidity ratios, plus Gaussian noise of the size the errors state; and
// it refuses runs that cannot resolve a parameter.
#include "coupling/analysis/ngf_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupling/analysis/fitting.hpp"

namespace gouge::fit {
namespace {

using continuum::Laws;
using continuum::ModelSpec;

ModelSpec truth() {
  ModelSpec m;
  m.nonlocal_amplitude = 1.0;
  m.bottom.fluidity_ratio = 0.5;
  m.top.fluidity_ratio = 3.0;
  m.cells = 192;
  return m;
}

/// A run of the true model with noise: slabs every 2 d, velocity errors `noise` x V.
ProfileRun synthetic(bool rate, double drive, double H, double noise, std::mt19937_64& rng) {
  ProfileRun r;
  r.name = (rate ? "rbc " : "sbc ") + std::to_string(drive);
  r.rate_controlled = rate;
  r.thickness = H;
  r.normal_stress = 1e-4;
  for (double y = 1.0; y < H; y += 2.0) r.y.push_back(y);
  if (rate)
    r.wall_velocity = drive;
  else
    r.friction = drive;
  const NgfPrediction exact = predict_ngf(r, Laws{}, truth());
  EXPECT_TRUE(exact.ok);
  // The true wall velocity (SBC: the model's) sets the error scale.
  const double V = rate ? drive : exact.velocity.back() * H / r.y.back();
  std::normal_distribution<double> unit(0.0, 1.0);
  r.velocity_err.assign(r.y.size(), noise * V);
  r.shear_rate_err = shear_rate_errors(r.y, r.velocity_err);
  for (std::size_t i = 0; i < r.y.size(); ++i) {
    r.velocity.push_back(exact.velocity[i] + r.velocity_err[i] * unit(rng));
    r.shear_rate.push_back(exact.shear_rate[i] + r.shear_rate_err[i] * unit(rng));
  }
  if (rate) {
    r.friction_err = 0.002;
    r.friction = exact.friction + r.friction_err * unit(rng);
  } else {
    r.wall_velocity = V;
    r.inertial_number_err = 0.02 * exact.inertial_number;
    r.inertial_number = exact.inertial_number + r.inertial_number_err * unit(rng);
  }
  return r;
}

/// Four runs (RBC at I ~ 0.004, 0.02, 0.07 on H = 48, SBC at mu = 0.30 on H = 32) with
/// velocity noise 0.5% of V, drawn with `seed`.
std::vector<ProfileRun> four_runs(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return {synthetic(true, 2e-3, 48, 0.005, rng), synthetic(true, 1e-2, 48, 0.005, rng),
          synthetic(true, 3e-2, 48, 0.005, rng), synthetic(false, 0.30, 32, 0.005, rng)};
}

TEST(NgfFit, RecoversKnownParametersExactlyWithoutNoise) {
  // Noise-free runs (velocity noise 1e-7 of V): the fit lands on the truth to 1e-4.
  std::mt19937_64 rng(1);
  const std::vector<ProfileRun> runs = {synthetic(true, 2e-3, 48, 1e-7, rng), synthetic(true, 3e-2, 48, 1e-7, rng),
                                        synthetic(false, 0.30, 32, 1e-7, rng)};
  const NgfFit f = fit_ngf(runs, Laws{}, ModelSpec{}, NgfFitOptions{});
  ASSERT_TRUE(f.ok) << f.message;
  const double expected[3] = {1.0, 0.5, 3.0};
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(f.parameters[k].value, expected[k], 1e-4 * expected[k]);
}

TEST(NgfFit, IntervalsHoldTheTruthAsOftenAsTheyClaim) {
  // Twenty noise draws of the four runs: each 95% interval holds the truth in at least 17 of
  // them (for a calibrated interval, 16 or fewer has probability 1.6%); the estimates lie
  // within 10% of the truth (the noise allows ~2%); chi2/dof stays near 1 (the model is the
  // truth: the misfit is the noise). Measured: 20, 19 and 20 of 20.
  const double expected[3] = {1.0, 0.5, 3.0};
  int inside[3] = {0, 0, 0};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const NgfFit f = fit_ngf(four_runs(seed), Laws{}, ModelSpec{}, NgfFitOptions{});
    ASSERT_TRUE(f.ok) << "seed " << seed << ": " << f.message;
    EXPECT_LT(f.chi2_dof, 1.6) << seed;
    for (std::size_t k = 0; k < 3; ++k) {
      const NgfParameter& a = f.parameters[k];
      inside[k] += a.low <= expected[k] && expected[k] <= a.high;
      EXPECT_NEAR(a.value, expected[k], 0.1 * expected[k]) << a.key << " seed " << seed;
    }
  }
  for (std::size_t k = 0; k < 3; ++k) EXPECT_GE(inside[k], 17) << "parameter " << k;
  std::printf("95%% intervals holding the truth in 20 draws: %d, %d, %d\n", inside[0], inside[1], inside[2]);
}

TEST(NgfFit, ReportsCostAndBootstrap) {
  NgfFitOptions o;
  o.bootstrap = 8;
  const NgfFit f = fit_ngf(four_runs(3), Laws{}, ModelSpec{}, o);
  ASSERT_TRUE(f.ok) << f.message;
  EXPECT_GT(f.bootstrap_resamples, 4);
  EXPECT_GT(f.solves, 8 * 4);
  EXPECT_GT(f.cpu_seconds, 0.0);
  for (const NgfParameter& a : f.parameters) {
    EXPECT_LT(a.low_bootstrap, a.high_bootstrap) << a.key;
    EXPECT_LE(a.low_stated, a.value);
    EXPECT_GE(a.high_stated, a.value);
  }
  std::printf("chi2/dof %.3f over %zu points, %ld solves, %.3f CPU s, %d bootstrap refits\n", f.chi2_dof, f.points,
              f.solves, f.cpu_seconds, f.bootstrap_resamples);
}

TEST(NgfFit, RefusesRunsThatCannotResolveAParameter) {
  // One run whose profile noise (30% of V) swamps the nonlocal terms: the fit says which
  // parameter it cannot determine, not a number.
  std::mt19937_64 rng(7);
  const std::vector<ProfileRun> runs = {synthetic(true, 1e-2, 48, 0.3, rng)};
  const NgfFit f = fit_ngf(runs, Laws{}, ModelSpec{}, NgfFitOptions{});
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.message.find("do not resolve"), std::string::npos) << f.message;
  EXPECT_TRUE(f.message.find("nonlocal_amplitude") != std::string::npos ||
              f.message.find("wall_fluidity_ratio") != std::string::npos)
      << f.message;
}

TEST(NgfFit, RefusesAProfileWithoutErrors) {
  ProfileRun r;
  r.name = "bare";
  r.thickness = 24;
  r.normal_stress = 1e-4;
  r.wall_velocity = 1e-2;
  r.y = {1, 2, 3};
  r.velocity = {0, 1, 2};
  const NgfFit f = fit_ngf({r}, Laws{}, ModelSpec{}, NgfFitOptions{});
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.message.find("bare: no usable profile"), std::string::npos) << f.message;
}

}  // namespace
}  // namespace gouge::fit

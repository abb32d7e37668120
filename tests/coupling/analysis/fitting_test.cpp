// Fitting: coverage of the confidence intervals, tail lengths, localization against a null.
#include "coupling/analysis/fitting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupling/analysis/localization.hpp"

namespace gouge {
namespace {

TEST(Fitting, PowerLawIntervalsCoverTheTrueParametersNinetyFivePercentOfTheTime) {
  // 400 synthetic data sets of Eq. 5 at 12 inertial numbers in [1e-3, 0.2] with Gaussian
  // noise of the stated sigma: each 95% interval should contain the truth in ~95% of trials.
  // Binomial spread for 400 trials: sqrt(0.95*0.05/400) = 1.1%, so accept 91-99%.
  const double c = 0.258, a = 0.85, b = 0.81;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 1.0);
  int covered[3] = {0, 0, 0}, trials = 400;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x, y, s;
    for (int k = 0; k < 12; ++k) {
      const double I = 1e-3 * std::pow(200.0, k / 11.0), sigma = 0.003 + 0.02 * I;
      x.push_back(I);
      s.push_back(sigma);
      y.push_back(c + a * std::pow(I, b) + sigma * noise(rng));
    }
    const fit::PowerLawFit f = fit::fit_power_law(x, y, s, 0.25, 1.0, 0.8);
    ASSERT_EQ(f.status, fit::FitStatus::converged) << f.message;
    // The errors are right here, so the stated-error intervals are the exact 95% ones (the
    // quoted ones, widened when chi2/dof happens to exceed 1, cover more: checked below).
    covered[0] += f.offset_ci_stated.low <= c && c <= f.offset_ci_stated.high;
    covered[1] += f.amplitude_ci_stated.low <= a && a <= f.amplitude_ci_stated.high;
    covered[2] += f.exponent_ci_stated.low <= b && b <= f.exponent_ci_stated.high;
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(covered[k], 0.91 * trials) << "parameter " << k;
    EXPECT_LT(covered[k], 0.99 * trials) << "parameter " << k;
  }
}

TEST(Fitting, DataScatteringThreeTimesTheirErrorsGetIntervalsScaledByTheMisfit) {
  // Eq. 5 at 12 points whose scatter is 3x the stated sigma: chi2/dof is then distributed as
  // chi2_9 itself (mean 9), so the quoted intervals are sqrt(chi2/dof) ~ 2.9x the stated-error
  // ones on average; >= 2x fails when chi2_9 < 4, in 8.9% of trials (the test allows 15%). They
  // cover the truth about 95% of the time, where the stated ones cover it ~55% (t quantile
  // 2.26 / 3 sigma). 300 trials: binomial spread 1.3-2.9%, so accept > 90% and < 75%.
  const double c = 0.258, a = 0.85, b = 0.81;
  std::mt19937_64 rng(43);
  std::normal_distribution<double> noise(0.0, 1.0);
  int scaled_covers = 0, stated_covers = 0, narrow = 0;
  double ratio_sum = 0;
  const int trials = 300;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> x, y, s;
    for (int k = 0; k < 12; ++k) {
      const double I = 1e-3 * std::pow(200.0, k / 11.0), sigma = 0.003 + 0.02 * I;
      x.push_back(I);
      s.push_back(sigma);
      y.push_back(c + a * std::pow(I, b) + 3.0 * sigma * noise(rng));
    }
    const fit::PowerLawFit f = fit::fit_power_law(x, y, s, 0.25, 1.0, 0.8);
    ASSERT_EQ(f.status, fit::FitStatus::converged) << f.message;
    const double scaled = f.offset_ci.high - f.offset_ci.low, stated = f.offset_ci_stated.high - f.offset_ci_stated.low;
    narrow += scaled < 2.0 * stated;
    ratio_sum += scaled / stated;
    EXPECT_NEAR(scaled / stated, f.misfit_scale, 1e-9);
    scaled_covers += f.offset_ci.low <= c && c <= f.offset_ci.high;
    stated_covers += f.offset_ci_stated.low <= c && c <= f.offset_ci_stated.high;
  }
  EXPECT_GE(ratio_sum / trials, 2.5);
  EXPECT_LE(narrow, 45);
  EXPECT_GT(scaled_covers, 0.90 * trials);
  EXPECT_LT(stated_covers, 0.75 * trials);
}

TEST(Fitting, BootstrapOverGroupsWidensWhenGroupsScatter) {
  // 8 physical scenes along Eq. 5, 3 seeds each; each scene has its own offset (sample scatter
  // 0.004, unknown to the stated errors 0.001). Resampling whole scenes sees that scatter: the
  // bootstrap interval of mu_qs is wider than the stated one by > 1.5x (expected ~3x).
  const double c = 0.258, a = 0.85, b = 0.81;
  std::mt19937_64 rng(44);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x, y, s;
  std::vector<std::size_t> group;
  for (std::size_t g = 0; g < 8; ++g) {
    const double I = 1e-3 * std::pow(200.0, g / 7.0), offset = 0.004 * noise(rng);
    for (int seed = 0; seed < 3; ++seed) {
      x.push_back(I);
      y.push_back(c + a * std::pow(I, b) + offset + 0.001 * noise(rng));
      s.push_back(0.001);
      group.push_back(g);
    }
  }
  fit::PowerLawFit f = fit::fit_power_law(x, y, s, 0.25, 1.0, 0.8);
  ASSERT_EQ(f.status, fit::FitStatus::converged);
  fit::bootstrap_over_groups(f, x, y, s, group, 400, 1);
  EXPECT_GE(f.bootstrap_resamples, 300);
  const double stated = f.offset_ci_stated.high - f.offset_ci_stated.low;
  EXPECT_GT(f.offset_ci_bootstrap.high - f.offset_ci_bootstrap.low, 1.5 * stated);
}

TEST(Fitting, VerdictAgainstThePaperNeedsOverlapAndAComparableWidth) {
  EXPECT_EQ(fit::compare_with_paper({0.255, 0.261}, 0.258, 0.002).verdict, "consistent");  // 1.5x
  const fit::PaperComparison wide = fit::compare_with_paper({0.240, 0.270}, 0.258, 0.002);
  EXPECT_EQ(wide.verdict, "not decided");
  EXPECT_NEAR(wide.width_ratio, 7.5, 1e-9);
  EXPECT_EQ(fit::compare_with_paper({0.262, 0.266}, 0.258, 0.002).verdict, "differs");
}

TEST(Fitting, TooFewPointsAndBadWeightsAreReported) {
  EXPECT_EQ(fit::fit_power_law({1e-2, 2e-2}, {0.3, 0.31}, {1e-3, 1e-3}, 0.25, 1, 0.8).status,
            fit::FitStatus::too_few_points);
  EXPECT_EQ(
      fit::fit_power_law({1e-2, 2e-2, 3e-2, 4e-2}, {0.3, 0.31, 0.32, 0.33}, {1e-3, 0, 1e-3, 1e-3}, 0.25, 1, 0.8).status,
      fit::FitStatus::too_few_points);
}

TEST(Fitting, SbcShiftRecoversItsCoefficient) {
  std::vector<double> mu, N, I, err;
  for (double n : {1e-6, 1e-5, 1e-4, 1e-3})
    for (double m : {0.27, 0.30, 0.34}) {
      const double i0 = std::pow((m - 0.258) / 0.85, 1 / 0.81);
      mu.push_back(m), N.push_back(n), I.push_back(i0 * (1 + 0.17 * std::pow(n, 0.3) / (m - 0.258))),
          err.push_back(1e-3 * I.back());
    }
  const fit::LinearFit f = fit::fit_sbc_shift(mu, N, I, err, 0.258, 0.85, 0.81, 0.3);
  ASSERT_EQ(f.status, fit::FitStatus::converged);
  EXPECT_NEAR(f.value, 0.17, 1e-9);  // exact data
}

TEST(Fitting, TailFitRecoversAKnownDecayLength) {
  // gammadot = bulk + A exp(-y / xi) at the bottom, the mirror at the top, with 1% noise.
  const double H = 60, xi = 3.5, bulk = 1e-4;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> y, rate;
  for (int k = 0; k < 120; ++k) {
    const double yk = (k + 0.5) * H / 120;
    y.push_back(yk);
    rate.push_back(bulk + 5e-4 * (std::exp(-yk / xi) + std::exp(-(H - yk) / xi)) * (1 + noise(rng)));
  }
  for (int wall : {0, 1}) {
    const fit::TailFit t = fit::fit_tail(y, rate, H, wall, bulk, 0.4 * H);
    ASSERT_EQ(t.status, fit::FitStatus::converged);
    EXPECT_NEAR(t.length, xi, 3 * t.length_err + 0.02 * xi);  // within its error (and 2% for the floor cut)
    EXPECT_LT(t.length_err, 0.1 * xi);
  }
  // Across runs: xi = A (mu - mu_qs)^-alpha.
  std::vector<double> mus{0.27, 0.29, 0.32, 0.36}, lengths, errs;
  for (double m : mus) lengths.push_back(0.7 * std::pow(m - 0.258, -0.45)), errs.push_back(0.02 * lengths.back());
  const fit::ScalingFit s = fit::fit_tail_scaling(mus, lengths, errs, 0.258);
  EXPECT_NEAR(s.alpha, 0.45, 1e-9);
  EXPECT_NEAR(s.prefactor, 0.7, 1e-9);
}

TEST(Fitting, TailAmplitudeAtAFixedExponentAndScatterWidensTheExponentsError) {
  std::vector<double> mus, lengths, errs;
  for (double mu : {0.27, 0.29, 0.31, 0.34, 0.38}) {
    mus.push_back(mu);
    lengths.push_back(0.9 / std::sqrt(mu - 0.258));
    errs.push_back(0.05 * lengths.back());
  }
  const fit::AmplitudeFit a = fit::fit_tail_amplitude(mus, lengths, errs, 0.258, 0.5);
  EXPECT_NEAR(a.prefactor, 0.9, 1e-12);  // exact data
  const double exact_err = fit::fit_tail_scaling(mus, lengths, errs, 0.258).alpha_err;
  // The same points scattered by +-30% while claiming 5% errors: chi2/dof ~ 36, so the
  // exponent's error grows about sqrt(36) = 6 fold.
  std::vector<double> scattered = lengths;
  const double factors[] = {1.3, 0.7, 1.3, 0.7, 1.3};
  for (std::size_t k = 0; k < scattered.size(); ++k) scattered[k] *= factors[k];
  const double widened = fit::fit_tail_scaling(mus, scattered, errs, 0.258).alpha_err;
  EXPECT_GT(widened, 3.0 * exact_err);
}

TEST(Localization, SeparatesASyntheticBandFromALinearProfileAgainstTheNull) {
  const double H = 48, V = 1.0;
  std::vector<double> y;
  for (int k = 0; k < 24; ++k) y.push_back(2.0 * k + 1.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_real_distribution<double> where(10, 38);
  std::vector<std::vector<double>> band_frames, linear_frames, porosity;
  for (int f = 0; f < 60; ++f) {
    const double centre = where(rng);  // a migrating band 6 d wide
    std::vector<double> b, l, p(y.size(), 0.19);
    for (double yk : y) {
      b.push_back(V / (1 + std::exp(-(yk - centre) / 1.5)) + noise(rng));
      l.push_back(V * yk / H + noise(rng));
    }
    band_frames.push_back(b);
    linear_frames.push_back(l);
    porosity.push_back(p);
  }
  const LocalizationReport banded = analyse_localization(band_frames, porosity, y, V, H, 6.0);
  const LocalizationReport linear = analyse_localization(linear_frames, porosity, y, V, H, 6.0);
  EXPECT_GT(banded.banded_fraction, 0.9);
  EXPECT_LT(linear.banded_fraction, 0.15);  // the null's 5% plus chance
  EXPECT_GT(banded.centre_spread, 4.0);     // the band migrates
}

TEST(Localization, SpatiallyCorrelatedFluctuationsOfUniformShearAreNotBands) {
  // Uniform shear plus smooth fluctuations: sine modes 1-4 of H with the rms amplitudes the
  // DEM's instantaneous profiles have at I = 1e-2, H = 96 (0.015, 0.03, 0.02, 0.015 V;
  // data/rbc_H96/runs_high/scene3.h5). White noise of the measured second differences cannot
  // reproduce them, so against that null alone many such frames counted as banded; the
  // geometric bound keeps them out.
  const double H = 96, V = 1.0;
  std::vector<double> y;
  for (int k = 0; k < 48; ++k) y.push_back(2.0 * k + 1.0);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<std::vector<double>> frames, porosity;
  for (int f = 0; f < 80; ++f) {
    std::vector<double> v, p(y.size(), 0.19);
    const double a[4] = {0.015 * gauss(rng), 0.03 * gauss(rng), 0.02 * gauss(rng), 0.015 * gauss(rng)};
    for (double yk : y) {
      double fluctuation = 0;
      for (int m = 0; m < 4; ++m) fluctuation += a[m] * std::sin((m + 1) * M_PI * yk / H);
      v.push_back(V * (yk / H + fluctuation) + 0.002 * gauss(rng));
    }
    frames.push_back(v);
    porosity.push_back(p);
  }
  const LocalizationReport r = analyse_localization(frames, porosity, y, V, H, 6.0);
  EXPECT_LT(r.null_threshold, 0.8);  // the white-noise null sits close to the uniform index ...
  std::size_t below_null = 0;
  for (double index : r.index) below_null += index < r.null_threshold;
  EXPECT_GT(below_null, r.frames / 4);  // ... and these fluctuations fall below it often,
  EXPECT_EQ(r.banded_fraction, 0.0);    // but none reaches a band's index
}

}  // namespace
}  // namespace gouge

namespace gouge {
namespace {

TEST(SampleScatter, RecoversTheScatterBetweenSeedsBeyondTheBatchErrors) {
  // 40 groups of 3 "seeds": each run = group value + sample offset (sigma_s = 0.004) + batch
  // noise (its stated error 0.002). The pooled excess variance estimates sigma_s^2 from 80
  // degrees of freedom: relative error of sigma_s ~ 1/sqrt(2 * 80) x (1 + (0.002/0.004)^2) ~ 10%,
  // so 30% is a 3-sigma bound. Lone runs do not count; no scatter beyond the errors gives ~0.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<double> values, errors, flat;
  std::vector<std::size_t> group;
  for (std::size_t g = 0; g < 40; ++g)
    for (int s = 0; s < 3; ++s) {
      const double base = 0.26 + 0.001 * g, batch = 0.002 * gauss(rng);
      values.push_back(base + 0.004 * gauss(rng) + batch);
      flat.push_back(base + batch);
      errors.push_back(0.002);
      group.push_back(g);
    }
  values.push_back(1.0), errors.push_back(0.002), group.push_back(99);  // alone: ignored
  flat.push_back(1.0);
  const fit::SampleScatter s = fit::sample_scatter(values, errors, group);
  EXPECT_EQ(s.groups, 40u);
  EXPECT_EQ(s.runs, 120u);
  EXPECT_NEAR(s.sigma, 0.004, 0.3 * 0.004);
  EXPECT_LT(fit::sample_scatter(flat, errors, group).sigma, 0.0015);  // batch errors explain it all
}

}  // namespace
}  // namespace gouge

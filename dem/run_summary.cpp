#include "dem/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/units.hpp"

namespace gouge::dem {

namespace {

Estimate estimate_of(const std::vector<double>& values, std::size_t first, std::size_t last) {
  const SeriesStatistic s = series_statistic(values, first, last);
  return {s.mean, s.error, s.independent_samples};
}

template <class Member>
std::vector<double> column(const std::vector<SeriesSample>& series, Member member) {
  std::vector<double> v(series.size());
  for (std::size_t k = 0; k < series.size(); ++k) v[k] = member(series[k]);
  return v;
}

/// Step 1: the end of the flowing part (a stopped run: where its stop window began).
std::size_t flowing_end(const std::vector<SeriesSample>& series, const SeriesContext& c) {
  if (c.state != RunState::stopped) return series.size();
  const double t_end = c.stop_time - c.stop_window_time;
  std::size_t k = 0;
  while (k < series.size() && series[k].time < t_end) ++k;
  return k;
}

/// Step 2: MSER over the block means of friction, porosity and centre-of-mass velocity.
std::size_t transient_cut(const std::vector<SeriesSample>& series, std::size_t blocks, std::size_t spb) {
  std::vector<double> friction(blocks), porosity(blocks), com(blocks);
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t k = b * spb; k < (b + 1) * spb; ++k) {
      friction[b] += series[k].friction_boundary / static_cast<double>(spb);
      porosity[b] += series[k].porosity / static_cast<double>(spb);
      com[b] += series[k].com_velocity_x / static_cast<double>(spb);
    }
  }
  return std::max({mser_truncation(friction), mser_truncation(porosity), mser_truncation(com)});
}

/// Step 3: the headline quantities of the verdict.
std::vector<NamedSeries> headline_series(const std::vector<SeriesSample>& series, const SeriesContext& c) {
  std::vector<NamedSeries> q;
  if (c.mode == LoadingMode::stress) {
    q.push_back({"inertial_number", column(series, [&](const SeriesSample& s) {
                   return units::inertial_number(s.top_velocity_x, s.thickness, c.normal_stress);
                 })});
  } else {
    q.push_back({"friction_boundary", column(series, [](const SeriesSample& s) { return s.friction_boundary; })});
  }
  q.push_back({"porosity", column(series, [](const SeriesSample& s) { return s.porosity; })});
  if (c.mode == LoadingMode::rate)
    q.push_back({"thickness", column(series, [](const SeriesSample& s) { return s.thickness; })});
  return q;
}

void judge(SeriesSummary& out, const std::vector<SeriesSample>& series, const SeriesContext& c, std::size_t blocks) {
  out.judgement = judge_steady(headline_series(series, c), out.first_sample, out.end_sample, c.criteria);
  out.state = c.state;
  if (c.state == RunState::transient) {
    out.reason = "the time limit run.max_time ended the run before its strain";
  } else if (c.state == RunState::steady) {
    if (blocks < 4 || out.first_block + 1 >= blocks / 2) {
      out.state = RunState::transient;
      out.reason = "the start-up transient does not end in the first half of the run (MSER cut at block " +
                   std::to_string(out.first_block) + " of " + std::to_string(blocks) + ")";
    } else if (!out.judgement.steady) {
      out.state = RunState::transient;
      out.reason = out.judgement.reason;
    }
  }
}

/// Step 4 for the series: means, errors and independent samples of the kept samples.
/// The estimate the verdict already computed for a headline quantity over the same samples, or
/// (a quantity the verdict does not judge under this loading) computed here.
Estimate judged_or(const SeriesSummary& out, const std::string& name, const std::vector<double>& values) {
  for (const QuantityJudgement& q : out.judgement.quantities)
    if (q.name == name) return {q.statistic.mean, q.statistic.error, q.statistic.independent_samples};
  return estimate_of(values, out.first_sample, out.end_sample);
}

double mean_of(const std::vector<double>& v, std::size_t first, std::size_t last) {
  double sum = 0.0;
  for (std::size_t k = first; k < last && k < v.size(); ++k) sum += v[k];
  return last > first ? sum / static_cast<double>(last - first) : 0.0;
}

void headline_numbers(SeriesSummary& out, const std::vector<SeriesSample>& series, const SeriesContext& c) {
  const std::size_t a = out.first_sample, e = out.end_sample;
  const double N = c.normal_stress;
  out.normal_stress = N;
  const double velocity = mean_of(column(series, [](const SeriesSample& s) { return s.top_velocity_x; }), a, e);
  const double thickness = mean_of(column(series, [](const SeriesSample& s) { return s.thickness; }), a, e);
  out.wall_velocity = velocity;
  out.thickness = thickness;
  out.nominal_shear_rate = thickness > 0 ? velocity / thickness : 0.0;
  const Estimate I = judged_or(out, "inertial_number", column(series, [&](const SeriesSample& s) {
                                 return units::inertial_number(s.top_velocity_x, s.thickness, N);
                               }));
  out.inertial_number = {thickness > 0 ? units::inertial_number(velocity, thickness, N) : 0.0, I.error, I.samples};
  out.friction_boundary =
      judged_or(out, "friction_boundary", column(series, [](const SeriesSample& s) { return s.friction_boundary; }));
  // SBC: mu = tau/N is imposed (no error, no samples behind it); RBC: the boundary friction.
  out.friction = c.mode == LoadingMode::stress ? Estimate{c.shear_stress / N, 0.0, 0.0} : out.friction_boundary;
  out.porosity = judged_or(out, "porosity", column(series, [](const SeriesSample& s) { return s.porosity; }));
  out.shear_stress_fluctuation =
      standard_deviation(column(series, [](const SeriesSample& s) { return s.shear_stress_boundary; }), a, e) / N;
  const double v_ref = velocity != 0.0 ? velocity : 1.0;
  const Estimate sb = estimate_of(column(series, [](const SeriesSample& s) { return s.first_layer_bottom_vx; }), a, e);
  const Estimate st =
      estimate_of(column(series, [](const SeriesSample& s) { return s.top_velocity_x - s.first_layer_top_vx; }), a, e);
  out.slip_bottom = {sb.value / v_ref, sb.error / std::abs(v_ref), sb.samples};
  out.slip_top = {st.value / v_ref, st.error / std::abs(v_ref), st.samples};
}

double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double denom = n * sxx - sx * sx;
  return denom != 0.0 ? (n * sxy - sx * sy) / denom : 0.0;
}

/// Step 4 for the profiles: the kept blocks, slabs at fixed fractions of the mean H.
void profile_numbers(RunSummary& out, const ShearRun& run) {
  const std::size_t n = run.grid.count;
  const double H = out.thickness > 0 ? out.thickness : run.thickness0;
  const double exclusion = run.scene.run.wall_exclusion;
  out.y.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.y[k] = (static_cast<double>(k) + 0.5) * H / static_cast<double>(n);
  std::vector<std::vector<double>> vel_blocks(n), por_blocks(n);
  std::vector<double> mu_blocks, bulk_blocks, central_y;
  for (std::size_t k = 0; k < n; ++k)
    if (std::abs(out.y[k] - 0.5 * H) <= 0.25 * H) central_y.push_back(out.y[k]);
  std::vector<double> sum_solid(n, 0), sum_free(n, 0), sum_av(n, 0), sum_sxy(n, 0), sum_syy(n, 0);
  std::size_t samples = 0;
  for (std::size_t b = out.first_block; b < out.end_block; ++b) {
    const ProfileBlock& blk = run.blocks[b];
    samples += blk.samples;
    double sxy = 0, syy = 0;
    std::vector<double> central_v;
    for (std::size_t k = 0; k < n; ++k) {
      sum_solid[k] += blk.solid_fraction[k];
      sum_free[k] += blk.free_area[k];
      sum_av[k] += blk.area_velocity[k];
      sum_sxy[k] += blk.stress_xy[k];
      sum_syy[k] += blk.stress_yy[k];
      const double v = blk.free_area[k] > 0 ? blk.area_velocity[k] / blk.free_area[k] : 0.0;
      vel_blocks[k].push_back(v);
      por_blocks[k].push_back(1.0 - blk.solid_fraction[k] / static_cast<double>(blk.samples));
      if (out.y[k] >= exclusion && out.y[k] <= H - exclusion) {
        sxy += blk.stress_xy[k];
        syy += blk.stress_yy[k];
      }
      if (std::abs(out.y[k] - 0.5 * H) <= 0.25 * H) central_v.push_back(v);
    }
    mu_blocks.push_back(syy != 0 ? sxy / syy : 0.0);
    bulk_blocks.push_back(central_y.size() >= 2 ? slope(central_y, central_v) : 0.0);
  }
  for (auto* v :
       {&out.velocity_x, &out.velocity_x_err, &out.velocity_x_samples, &out.porosity_profile, &out.porosity_profile_err,
        &out.porosity_profile_samples, &out.stress_xy, &out.stress_yy, &out.shear_rate})
    v->assign(n, 0.0);
  if (samples == 0) return;
  for (std::size_t k = 0; k < n; ++k) {
    out.velocity_x[k] = sum_free[k] > 0 ? sum_av[k] / sum_free[k] : 0.0;
    const Estimate v = estimate_of(vel_blocks[k], 0, series_end), p = estimate_of(por_blocks[k], 0, series_end);
    out.velocity_x_err[k] = v.error;
    out.velocity_x_samples[k] = v.samples;
    out.porosity_profile[k] = 1.0 - sum_solid[k] / static_cast<double>(samples);
    out.porosity_profile_err[k] = p.error;
    out.porosity_profile_samples[k] = p.samples;
    out.stress_xy[k] = sum_sxy[k] / static_cast<double>(samples);
    out.stress_yy[k] = sum_syy[k] / static_cast<double>(samples);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 == n ? k : k + 1;
    if (hi > lo) out.shear_rate[k] = (out.velocity_x[hi] - out.velocity_x[lo]) / (out.y[hi] - out.y[lo]);
  }
  out.friction_stress = estimate_of(mu_blocks, 0, series_end);
  out.bulk_shear_rate = estimate_of(bulk_blocks, 0, series_end);
}

}  // namespace

SeriesContext series_context(const ShearRun& run) {
  SeriesContext c;
  c.mode = run.system.loading.mode;
  c.normal_stress = run.system.loading.normal_stress;
  c.shear_stress = run.system.loading.shear_stress;
  c.samples_per_block = run.scene.run.samples_per_block;
  c.state = run.state;
  c.stop_time = run.stop_time;
  c.stop_window_time = run.scene.run.stop_window * std::sqrt(units::grain_density / c.normal_stress);
  c.criteria = {run.scene.run.steady_drift_z, run.scene.run.steady_min_samples};
  return c;
}

SeriesSummary summarise_series(const std::vector<SeriesSample>& series, const SeriesContext& c) {
  SeriesSummary out;
  const std::size_t spb = std::max<std::size_t>(1, c.samples_per_block);
  const std::size_t end = flowing_end(series, c);
  const std::size_t blocks = end / spb;  // complete blocks of the flowing part
  out.first_block = transient_cut(series, blocks, spb);
  out.end_block = blocks;
  out.first_sample = std::min(out.first_block * spb, series.empty() ? 0 : series.size() - 1);
  out.end_sample = std::max(out.first_sample, blocks * spb);
  if (!series.empty()) {
    out.transient_strain = series[out.first_sample].strain;
    out.transient_time = series[out.first_sample].time;
    out.flowing_end_time = series[out.end_sample > 0 ? out.end_sample - 1 : 0].time;
  }
  judge(out, series, c, blocks);
  headline_numbers(out, series, c);
  return out;
}

std::string momentum_balance(const Estimate& stress, const Estimate& boundary) {
  const double difference = std::abs(stress.value - boundary.value);
  const bool ok =
      difference <= 0.03 * std::abs(boundary.value) || difference <= 2.0 * std::hypot(stress.error, boundary.error);
  return ok ? "ok" : "violated";
}

RunSummary summarise(const ShearRun& run) {
  RunSummary out;
  static_cast<SeriesSummary&>(out) = summarise_series(run.series, series_context(run));
  out.stop_time = run.stop_time;
  out.stop_strain = run.stop_strain;
  profile_numbers(out, run);
  if (out.state == RunState::steady)
    out.momentum_balance = momentum_balance(out.friction_stress, out.friction_boundary);
  return out;
}

}  // namespace gouge::dem

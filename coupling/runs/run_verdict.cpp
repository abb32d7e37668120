#include "coupling/runs/run_verdict.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "common/units.hpp"
#include "coupling/io/result_reader.hpp"
#include "coupling/io/version.hpp"
#include "coupling/runs/dem_result.hpp"

namespace gouge::io {

namespace {

void write_estimate(hid_t g, const std::string& name, const dem::Estimate& e) {
  write_attribute(g, name, e.value);
  write_attribute(g, name + "_err", e.error);
  write_attribute(g, name + "_samples", e.samples);
}

std::vector<dem::SeriesSample> series_of(const ResultFile& r) {
  auto column = [&](const char* name) -> const std::vector<double>& {
    const auto it = r.series.find(name);
    if (it == r.series.end())
      throw std::invalid_argument(r.path + ": /series/" + name + " is missing (needed to judge the run again)");
    return it->second;
  };
  const auto& time = column("time");
  std::vector<dem::SeriesSample> out(time.size());
  const std::pair<const char*, double dem::SeriesSample::*> fields[] = {
      {"time", &dem::SeriesSample::time},
      {"strain", &dem::SeriesSample::strain},
      {"top_velocity_x", &dem::SeriesSample::top_velocity_x},
      {"thickness", &dem::SeriesSample::thickness},
      {"shear_stress_boundary", &dem::SeriesSample::shear_stress_boundary},
      {"normal_stress_boundary", &dem::SeriesSample::normal_stress_boundary},
      {"friction_boundary", &dem::SeriesSample::friction_boundary},
      {"porosity", &dem::SeriesSample::porosity},
      {"com_velocity_x", &dem::SeriesSample::com_velocity_x},
      {"kinetic_energy", &dem::SeriesSample::kinetic_energy},
      {"first_layer_bottom_vx", &dem::SeriesSample::first_layer_bottom_vx},
      {"first_layer_top_vx", &dem::SeriesSample::first_layer_top_vx}};
  for (const auto& [name, member] : fields) {
    const auto& v = column(name);
    if (v.size() != out.size())
      throw std::invalid_argument(r.path + ": /series/" + name + " has " + std::to_string(v.size()) +
                                  " samples, /series/time " + std::to_string(out.size()));
    for (std::size_t k = 0; k < out.size(); ++k) out[k].*member = v[k];
  }
  return out;
}

/// How the stored run ended, as the verdict needs it: a run that reached its strain (steady or
/// transient by the old rule) is judged as having reached it.
dem::RunState end_state(const ResultFile& r, const std::vector<dem::SeriesSample>& series) {
  if (r.state == "stopped") return dem::RunState::stopped;
  if (r.state == "running") return dem::RunState::running;
  if (r.state == "failed") return dem::RunState::failed;
  const bool reached = !series.empty() && series.back().strain >= r.scene.dem.run.strain * (1.0 - 1e-9);
  return reached ? dem::RunState::steady : dem::RunState::transient;
}

dem::SeriesContext context_of(const ResultFile& r, const std::vector<dem::SeriesSample>& series) {
  dem::SeriesContext c;
  const dem::DemScene& scene = r.scene.dem;
  c.mode = scene.loading.mode;
  c.normal_stress = r.get("normal_stress");
  c.shear_stress = c.mode == dem::LoadingMode::stress ? scene.loading.stress_ratio.value_or(0.0) * c.normal_stress : 0;
  c.samples_per_block = scene.run.samples_per_block;
  c.state = end_state(r, series);
  c.stop_time = r.has("stop_time") ? r.get("stop_time") : 0.0;
  c.stop_window_time = scene.run.stop_window * std::sqrt(units::grain_density / c.normal_stress);
  c.criteria = {scene.run.steady_drift_z, scene.run.steady_min_samples};
  return c;
}

}  // namespace

std::string verdict_rule(const dem::SteadyCriteria& c) {
  char text[200];
  std::snprintf(text, sizeof text,
                "gouge %s: MSER cut in the first half; |drift z| <= %g and >= %g independent samples per headline "
                "quantity",
                version().c_str(), c.max_drift_z, c.min_independent_samples);
  return text;
}

void write_series_verdict(hid_t g, const dem::SeriesSummary& s) {
  write_attribute(g, "state", std::string(dem::to_string(s.state)));
  write_attribute(g, "state_reason", s.reason);
  write_attribute(g, "verdict", verdict_rule(s.judgement.criteria));
  write_estimate(g, "inertial_number", s.inertial_number);
  write_estimate(g, "friction", s.friction);
  write_estimate(g, "friction_boundary", s.friction_boundary);
  write_estimate(g, "porosity", s.porosity);
  write_estimate(g, "slip_bottom", s.slip_bottom);
  write_estimate(g, "slip_top", s.slip_top);
  write_attribute(g, "normal_stress", s.normal_stress);
  write_attribute(g, "wall_velocity", s.wall_velocity);
  write_attribute(g, "thickness", s.thickness);
  write_attribute(g, "nominal_shear_rate", s.nominal_shear_rate);
  write_attribute(g, "shear_stress_fluctuation", s.shear_stress_fluctuation);
  write_attribute(g, "transient_strain", s.transient_strain);
  write_attribute(g, "transient_time", s.transient_time);
  write_attribute(g, "flowing_end_time", s.flowing_end_time);
  write_attribute(g, "kept_samples", static_cast<double>(s.end_sample - s.first_sample));
  for (const dem::QuantityJudgement& q : s.judgement.quantities) {
    write_attribute(g, "drift_z_" + q.name, q.drift.z);
    write_attribute(g, "first_half_" + q.name, q.drift.first_half);
    write_attribute(g, "second_half_" + q.name, q.drift.second_half);
    write_attribute(g, "independent_samples_" + q.name, q.statistic.independent_samples);
    write_attribute(g, "autocorrelation_time_" + q.name, q.statistic.autocorrelation_time);
  }
}

void write_localization_attributes(hid_t g, const LocalizationReport& loc) {
  write_attribute(g, "banded_fraction", loc.banded_fraction);
  write_attribute(g, "band_centre_spread", loc.centre_spread);
  write_attribute(g, "porosity_inside_band", loc.porosity_inside);
  write_attribute(g, "porosity_outside_band", loc.porosity_outside);
  write_attribute(g, "band_frames", static_cast<double>(loc.frames));
}

Rejudged rejudge_result(const std::string& path) {
  const ResultFile r = read_result(path);
  if (r.engine != "dem")
    throw std::invalid_argument(path + ": a " + r.engine + " result; gouge judge takes DEM results");
  const std::vector<dem::SeriesSample> series = series_of(r);
  const dem::SeriesContext context = context_of(r, series);
  const dem::SeriesSummary s = dem::summarise_series(series, context);
  Rejudged out{path, r.state, dem::to_string(s.state), s.reason};
  {  // changed in memory, then written whole: the file on disk is the old one until then
    H5Handle file = open_file_in_memory(path);
    H5Handle g = open_group(file, "summary");
    if (!r.has("profiles_transient_strain"))
      write_attribute(g, "profiles_transient_strain", r.has("transient_strain") ? r.get("transient_strain") : 0.0);
    write_series_verdict(g, s);
    ResultFile judged = r;
    judged.summary["transient_time"] = s.transient_time;
    judged.summary["flowing_end_time"] = s.flowing_end_time;
    judged.summary["wall_velocity"] = s.wall_velocity;
    judged.summary["thickness"] = s.thickness;
    write_localization_attributes(g, result_localization(judged));
    const dem::Estimate stress{r.has("friction_stress") ? r.get("friction_stress") : 0.0,
                               r.has("friction_stress_err") ? r.get("friction_stress_err") : 0.0, 0.0};
    write_attribute(g, "momentum_balance",
                    s.state == dem::RunState::steady && r.has("friction_stress")
                        ? dem::momentum_balance(stress, s.friction_boundary)
                        : std::string("not_checked"));
    g = H5Handle();
    save_memory_file(file, path);
  }
  return out;
}

}  // namespace gouge::io

#include "coupling/runs/dem_result.hpp"

#include <unistd.h>

#include <filesystem>

#include "common/units.hpp"
#include "coupling/io/hdf5_io.hpp"
#include "coupling/io/result_layout.hpp"
#include "coupling/io/version.hpp"
#include "coupling/runs/run_verdict.hpp"

namespace gouge::io {

namespace {

void write_run_attributes(hid_t g, const dem::ShearRun& run, const dem::RunSummary& s, const std::string& engine) {
  write_attribute(g, "dem_engine", engine);
  write_attribute(g, "friction_stress", s.friction_stress.value);
  write_attribute(g, "friction_stress_err", s.friction_stress.error);
  write_attribute(g, "friction_stress_samples", s.friction_stress.samples);
  write_attribute(g, "bulk_shear_rate", s.bulk_shear_rate.value);
  write_attribute(g, "bulk_shear_rate_err", s.bulk_shear_rate.error);
  write_attribute(g, "bulk_shear_rate_samples", s.bulk_shear_rate.samples);
  write_attribute(g, "momentum_balance", s.momentum_balance);
  write_attribute(g, "strain", run.strain());
  write_attribute(g, "stop_time", s.stop_time);
  write_attribute(g, "stop_strain", s.stop_strain);
  write_attribute(g, "grains", static_cast<double>(run.system.grains.free_count));
  write_attribute(g, "steps", static_cast<double>(run.system.step));
  write_attribute(g, "time_step", run.system.dt);
  write_attribute(g, "cpu_seconds", run.cpu_seconds);
  write_attribute(g, "wall_seconds", run.wall_seconds);
  write_attribute(g, "threads", static_cast<double>(run.system.threads));
  // Localization from the kept snapshots against its null, and porosity inside / outside the
  // fast zones (paper Sect. 6, Fig. 9b); see coupling/analysis/localization.hpp.
  write_localization_attributes(g, run_localization(run, s));
}

void write_profiles(hid_t file, const dem::RunSummary& s) {
  H5Handle g = create_group(file, "profiles");
  write_dataset(g, "y", s.y);
  write_dataset(g, "velocity_x", s.velocity_x);
  write_dataset(g, "velocity_x_err", s.velocity_x_err);
  write_dataset(g, "velocity_x_samples", s.velocity_x_samples);
  write_dataset(g, "shear_rate", s.shear_rate);
  write_dataset(g, "porosity", s.porosity_profile);
  write_dataset(g, "porosity_err", s.porosity_profile_err);
  write_dataset(g, "porosity_samples", s.porosity_profile_samples);
  write_dataset(g, "stress_xy", s.stress_xy);
  write_dataset(g, "stress_yy", s.stress_yy);
}

void write_series(hid_t file, const std::vector<dem::SeriesSample>& series) {
  H5Handle g = create_group(file, "series");
  auto column = [&](auto member) {
    std::vector<double> v(series.size());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = member(series[k]);
    return v;
  };
  using Q = dem::SeriesSample;
  write_dataset(g, "time", column([](const Q& q) { return q.time; }));
  write_dataset(g, "strain", column([](const Q& q) { return q.strain; }));
  write_dataset(g, "top_velocity_x", column([](const Q& q) { return q.top_velocity_x; }));
  write_dataset(g, "thickness", column([](const Q& q) { return q.thickness; }));
  write_dataset(g, "friction_boundary", column([](const Q& q) { return q.friction_boundary; }));
  write_dataset(g, "shear_stress_boundary", column([](const Q& q) { return q.shear_stress_boundary; }));
  write_dataset(g, "normal_stress_boundary", column([](const Q& q) { return q.normal_stress_boundary; }));
  write_dataset(g, "porosity", column([](const Q& q) { return q.porosity; }));
  write_dataset(g, "com_velocity_x", column([](const Q& q) { return q.com_velocity_x; }));
  write_dataset(g, "kinetic_energy", column([](const Q& q) { return q.kinetic_energy; }));
  write_dataset(g, "first_layer_bottom_vx", column([](const Q& q) { return q.first_layer_bottom_vx; }));
  write_dataset(g, "first_layer_top_vx", column([](const Q& q) { return q.first_layer_top_vx; }));
}

void write_snapshots(hid_t file, const dem::Snapshots& snapshots, const std::vector<double>& y) {
  H5Handle g = create_group(file, "snapshots");
  write_dataset(g, "time", snapshots.time);
  write_dataset(g, "velocity_x", snapshots.velocity_x);
  write_dataset(g, "porosity", snapshots.porosity);
  write_dataset(g, "y", y);
}

}  // namespace

void write_dem_result(const std::string& path, const std::string& scene_toml, const dem::ShearRun& run,
                      const dem::RunSummary& s, const std::string& dem_engine) {
  H5Handle file = create_memory_file();
  write_scene_group(file, scene_toml, std::string("dem"));
  {
    H5Handle g = create_group(file, "summary");
    write_series_verdict(g, s);
    write_run_attributes(g, run, s, dem_engine);
  }
  write_profiles(file, s);
  write_series(file, run.series);
  write_snapshots(file, run.snapshots, s.y);
  save_memory_file(file, path);
}

LocalizationReport run_localization(const dem::ShearRun& run, const dem::RunSummary& s) {
  const Frames kept = frames_between(run.snapshots.time, run.snapshots.velocity_x, run.snapshots.porosity,
                                     s.transient_time, s.flowing_end_time);
  return analyse_localization(kept.velocity, kept.porosity, s.y, s.wall_velocity, s.thickness,
                              run.scene.run.wall_exclusion);
}

LocalizationReport result_localization(const ResultFile& r) {
  dem::DemScene scene = r.scene.dem;
  dem::resolve_defaults(scene);
  const double V = r.get("wall_velocity"), H = r.get("thickness");
  if (r.snapshot_time.size() != r.snapshot_velocity.size() || !r.has("transient_time") || !r.has("flowing_end_time"))
    return analyse_localization(r.snapshot_velocity, r.snapshot_porosity, r.y, V, H, scene.run.wall_exclusion);
  const Frames kept = frames_between(r.snapshot_time, r.snapshot_velocity, r.snapshot_porosity, r.get("transient_time"),
                                     r.get("flowing_end_time"));
  return analyse_localization(kept.velocity, kept.porosity, r.y, V, H, scene.run.wall_exclusion);
}

}  // namespace gouge::io

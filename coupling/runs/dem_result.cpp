#include "coupling/runs/dem_result.hpp"

#include <unistd.h>

#include <filesystem>

#include "common/units.hpp"
#include "coupling/analysis/localization.hpp"
#include "coupling/io/hdf5_io.hpp"
#include "coupling/io/result_layout.hpp"
#include "coupling/io/version.hpp"

namespace gouge::io {

void write_dem_result(const std::string& path, const std::string& scene_toml, const dem::ShearRun& run,
                      const dem::RunSummary& s, const std::string& dem_engine) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    H5Handle file = create_file(tmp);
    write_scene_group(file, scene_toml, std::string("dem"));
    {
      H5Handle g = create_group(file, "summary");
      write_attribute(g, "state", std::string(dem::to_string(s.state)));
      write_attribute(g, "dem_engine", dem_engine);
      write_attribute(g, "inertial_number", s.inertial_number);
      write_attribute(g, "inertial_number_err", s.inertial_number_err);
      write_attribute(g, "friction", s.friction);
      write_attribute(g, "friction_err", s.friction_err);
      write_attribute(g, "friction_stress", s.friction_stress);
      write_attribute(g, "friction_stress_err", s.friction_stress_err);
      write_attribute(g, "friction_boundary", s.friction_boundary);
      write_attribute(g, "friction_boundary_err", s.friction_boundary_err);
      write_attribute(g, "porosity", s.porosity);
      write_attribute(g, "porosity_err", s.porosity_err);
      write_attribute(g, "normal_stress", s.normal_stress);
      write_attribute(g, "wall_velocity", s.wall_velocity);
      write_attribute(g, "thickness", s.thickness);
      write_attribute(g, "shear_stress_fluctuation", s.shear_stress_fluctuation);
      write_attribute(g, "slip_bottom", s.slip_bottom);
      write_attribute(g, "slip_bottom_err", s.slip_bottom_err);
      write_attribute(g, "slip_top", s.slip_top);
      write_attribute(g, "slip_top_err", s.slip_top_err);
      write_attribute(g, "bulk_shear_rate", s.bulk_shear_rate);
      write_attribute(g, "bulk_shear_rate_err", s.bulk_shear_rate_err);
      write_attribute(g, "nominal_shear_rate", s.nominal_shear_rate);
      write_attribute(g, "transient_strain", s.transient_strain);
      write_attribute(g, "strain", run.strain());
      write_attribute(g, "stop_time", s.stop_time);
      write_attribute(g, "stop_strain", s.stop_strain);
      write_attribute(g, "grains", static_cast<double>(run.system.grains.free_count));
      write_attribute(g, "steps", static_cast<double>(run.system.step));
      write_attribute(g, "time_step", run.system.dt);
      write_attribute(g, "cpu_seconds", run.cpu_seconds);
      write_attribute(g, "wall_seconds", run.wall_seconds);
      write_attribute(g, "threads", static_cast<double>(run.system.threads));
      // Localization from the snapshots against its null, and porosity inside / outside the
      // fast zones (paper Sect. 6, Fig. 9b); see coupling/analysis/localization.hpp.
      const LocalizationReport loc =
          analyse_localization(run.snapshots.velocity_x, run.snapshots.porosity, s.y, s.wall_velocity, s.thickness);
      write_attribute(g, "banded_fraction", loc.banded_fraction);
      write_attribute(g, "band_centre_spread", loc.centre_spread);
      write_attribute(g, "porosity_inside_band", loc.porosity_inside);
      write_attribute(g, "porosity_outside_band", loc.porosity_outside);
    }
    {
      H5Handle g = create_group(file, "profiles");
      write_dataset(g, "y", s.y);
      write_dataset(g, "velocity_x", s.velocity_x);
      write_dataset(g, "velocity_x_err", s.velocity_x_err);
      write_dataset(g, "shear_rate", s.shear_rate);
      write_dataset(g, "porosity", s.porosity_profile);
      write_dataset(g, "porosity_err", s.porosity_profile_err);
      write_dataset(g, "stress_xy", s.stress_xy);
      write_dataset(g, "stress_yy", s.stress_yy);
    }
    {
      H5Handle g = create_group(file, "series");
      auto column = [&](auto member) {
        std::vector<double> v(run.series.size());
        for (std::size_t k = 0; k < v.size(); ++k) v[k] = member(run.series[k]);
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
    {
      H5Handle g = create_group(file, "snapshots");
      write_dataset(g, "time", run.snapshots.time);
      write_dataset(g, "velocity_x", run.snapshots.velocity_x);
      write_dataset(g, "porosity", run.snapshots.porosity);
      write_dataset(g, "y", s.y);
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace gouge::io

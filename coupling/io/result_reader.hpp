#pragma once
// Reading gouge result files back (DEM or continuum): scene, summary, profiles, snapshots.
// Missing or foreign files are refused with std::invalid_argument naming the file and what
// is missing.
#include <map>
#include <string>
#include <vector>

#include "coupling/io/scene_file.hpp"

namespace gouge {

struct ResultFile {
  std::string path, engine, state;
  Scene scene;
  std::string scene_toml;
  std::map<std::string, double> summary;                        ///< numeric attributes of /summary
  std::map<std::string, std::string> text;                      ///< string attributes of /summary (state, model, ...)
  std::map<std::string, std::vector<double>> profiles, series;  ///< every 1D dataset of /profiles, /series
  std::vector<double> y, velocity_x, velocity_x_err, shear_rate, porosity;
  std::vector<double> snapshot_time;
  std::vector<std::vector<double>> snapshot_velocity, snapshot_porosity;
  double get(const std::string& key) const;  ///< throws std::invalid_argument if missing
  bool has(const std::string& key) const { return summary.count(key) > 0; }
};

ResultFile read_result(const std::string& path);

}  // namespace gouge

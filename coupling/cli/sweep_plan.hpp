#pragma once
// A sweep file read into the list of scenes it names (see sweep_command.hpp for the format).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gouge {

struct SweepPlan {
  std::string path;        ///< the sweep file
  std::string scene_path;  ///< base scene
  std::string engine;      ///< "continuum", "dem" (gouge's engine) or "lammps" (the same scenes by LAMMPS)
  long ranks = 1;          ///< lammps: MPI ranks of each scene's LAMMPS run
  std::filesystem::path output;
  long processes = 1;
  std::optional<std::string> model;
  std::vector<std::string> keys;               ///< swept keys, in table order
  std::vector<std::vector<std::string>> rows;  ///< per scene: one value (TOML text) per key
  std::vector<std::vector<std::string>> sets;  ///< per scene: "key=value" overrides
};

/// Reads and validates a sweep file and every scene it names (throws std::invalid_argument
/// naming the key for the first bad one); creates the output folder.
SweepPlan read_sweep_plan(const std::string& path);

/// "scene<i>": the stem of scene i's files in the output folder.
std::string scene_name(std::size_t i);
std::filesystem::path scene_result(const SweepPlan& plan, std::size_t i);
std::filesystem::path scene_done_marker(const SweepPlan& plan, std::size_t i);

/// table.csv's header (name, swept keys, result columns).
std::string table_header(const SweepPlan& plan);
/// The table of a DEM campaign from its result files ("missing" where a scene has none).
std::string dem_table(const SweepPlan& plan);

}  // namespace gouge

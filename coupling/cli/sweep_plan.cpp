#include "coupling/cli/sweep_plan.hpp"

#include <toml++/toml.h>

#include <sstream>
#include <stdexcept>

#include "coupling/io/result_reader.hpp"
#include "coupling/io/scene_file.hpp"

namespace gouge {

namespace {

/// One axis of the sweep: a [grid] key with its values, or all [zip] keys, whose lists
/// advance together (values[i] holds one entry per key).
struct Axis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  ///< as TOML text
};

/// Every combination of one value tuple per axis, flattened to one value per key.
std::vector<std::vector<std::string>> product(const std::vector<Axis>& axes) {
  std::vector<std::vector<std::string>> rows{{}};
  for (const auto& a : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& r : rows)
      for (const auto& v : a.values) {
        auto row = r;
        row.insert(row.end(), v.begin(), v.end());
        next.push_back(row);
      }
    rows = std::move(next);
  }
  return rows;
}

std::string value_text(const toml::node& n) {
  std::ostringstream s;
  if (auto v = n.value<double>()) {
    s.precision(12);
    s << *v;
  } else if (auto t = n.value<std::string>()) {
    s << *t;
  } else {
    throw std::invalid_argument("sweep grid values must be numbers or strings");
  }
  return s.str();
}

std::vector<Axis> read_axes(const toml::table& sweep, const std::string& path) {
  const toml::table* grid = sweep["grid"].as_table();
  const toml::table* zip = sweep["zip"].as_table();
  if ((!grid || grid->empty()) && (!zip || zip->empty()))
    throw std::invalid_argument(path + ": [grid] and [zip] are both missing or empty");
  std::vector<Axis> axes;
  if (grid)
    for (auto&& [k, v] : *grid) {
      Axis a{{std::string(k.str())}, {}};
      const toml::array* arr = v.as_array();
      if (!arr || arr->empty()) throw std::invalid_argument("grid." + a.keys[0] + ": expected a non-empty list");
      for (const auto& item : *arr) a.values.push_back({value_text(item)});
      axes.push_back(std::move(a));
    }
  if (zip && !zip->empty()) {
    Axis a;
    for (auto&& [k, v] : *zip) {
      const std::string key(k.str());
      const toml::array* arr = v.as_array();
      if (!arr || arr->empty()) throw std::invalid_argument("zip." + key + ": expected a non-empty list");
      if (!a.keys.empty() && arr->size() != a.values.size())
        throw std::invalid_argument("zip." + key + ": " + std::to_string(arr->size()) + " values, allowed exactly " +
                                    std::to_string(a.values.size()) + " (zip lists advance together)");
      a.values.resize(arr->size());
      for (std::size_t i = 0; i < arr->size(); ++i) a.values[i].push_back(value_text((*arr)[i]));
      a.keys.push_back(key);
    }
    axes.push_back(std::move(a));
  }
  return axes;
}

}  // namespace

SweepPlan read_sweep_plan(const std::string& path) {
  toml::table sweep;
  try {
    sweep = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(path + ": TOML syntax error: " + std::string(e.description()));
  } catch (const std::exception&) {
    throw std::invalid_argument(path + ": sweep file not found or unreadable");
  }
  for (auto&& [k, v] : sweep) {
    const std::string key(k.str());
    if (key != "scene" && key != "engine" && key != "output" && key != "processes" && key != "ranks" &&
        key != "model" && key != "grid" && key != "zip")
      throw std::invalid_argument("unknown key " + key + " in " + path +
                                  " (allowed: scene, engine, output, processes, ranks, model, grid, zip)");
  }
  SweepPlan plan;
  plan.path = path;
  const std::filesystem::path base_dir = std::filesystem::path(path).parent_path();
  const auto scene_rel = sweep["scene"].value<std::string>();
  if (!scene_rel) throw std::invalid_argument(path + ": scene: missing (path of the base scene)");
  plan.scene_path = (base_dir / *scene_rel).string();
  plan.engine = sweep["engine"].value_or<std::string>("continuum");
  if (plan.engine != "continuum" && plan.engine != "dem" && plan.engine != "lammps")
    throw std::invalid_argument("engine = \"" + plan.engine + "\": allowed continuum, dem or lammps");
  plan.ranks = sweep["ranks"].value_or<long>(1);
  if (plan.ranks < 1 || plan.ranks > 4096)
    throw std::invalid_argument("ranks = " + std::to_string(plan.ranks) + ": allowed range [1, 4096]");
  if (plan.ranks != 1 && plan.engine != "lammps")
    throw std::invalid_argument("ranks = " + std::to_string(plan.ranks) + ": only with engine = \"lammps\"");
  plan.output = base_dir / sweep["output"].value_or<std::string>("sweep");
  plan.processes = sweep["processes"].value_or<long>(1);
  if (plan.processes < 1 || plan.processes > 256)
    throw std::invalid_argument("processes = " + std::to_string(plan.processes) + ": allowed range [1, 256]");
  plan.model = sweep["model"].value<std::string>();
  const std::vector<Axis> axes = read_axes(sweep, path);
  for (const auto& a : axes) plan.keys.insert(plan.keys.end(), a.keys.begin(), a.keys.end());
  plan.rows = product(axes);
  // Validate every scene before running any.
  for (const auto& row : plan.rows) {
    std::vector<std::string> s;
    for (std::size_t k = 0; k < plan.keys.size(); ++k) s.push_back(plan.keys[k] + "=" + row[k]);
    load_scene(plan.scene_path, s);
    plan.sets.push_back(std::move(s));
  }
  std::filesystem::create_directories(plan.output);
  return plan;
}

std::string scene_name(std::size_t i) { return "scene" + std::to_string(i); }
std::filesystem::path scene_result(const SweepPlan& plan, std::size_t i) {
  return plan.output / (scene_name(i) + ".h5");
}
std::filesystem::path scene_done_marker(const SweepPlan& plan, std::size_t i) {
  return plan.output / (scene_name(i) + ".done");
}

std::string table_header(const SweepPlan& plan) {
  std::ostringstream table;
  table << "name";
  for (const auto& k : plan.keys) table << "," << k;
  table << ",state,inertial_number,friction,porosity,wall_velocity,thickness,cpu_seconds\n";
  return table.str();
}

std::string dem_table(const SweepPlan& plan) {
  std::ostringstream table;
  table << table_header(plan);
  for (std::size_t i = 0; i < plan.rows.size(); ++i) {
    const auto path = scene_result(plan, i);
    table << scene_name(i);
    for (const auto& v : plan.rows[i]) table << "," << v;
    if (!std::filesystem::exists(path)) {
      table << ",missing,,,,,,\n";
      continue;
    }
    const ResultFile r = read_result(path.string());
    table << "," << r.state << "," << r.get("inertial_number") << "," << r.get("friction") << "," << r.get("porosity")
          << "," << r.get("wall_velocity") << "," << r.get("thickness") << "," << r.get("cpu_seconds") << "\n";
  }
  return table.str();
}

}  // namespace gouge

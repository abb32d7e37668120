#include "coupling/sweep_command.hpp"

#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "coupling/checkpoint.hpp"
#include "coupling/continuum_run.hpp"
#include "coupling/result_reader.hpp"

namespace gouge {

namespace {

struct Axis {
  std::string key;
  std::vector<std::string> values;  ///< as TOML text
};

std::vector<std::vector<std::string>> product(const std::vector<Axis>& axes) {
  std::vector<std::vector<std::string>> rows{{}};
  for (const auto& a : axes) {
    std::vector<std::vector<std::string>> next;
    for (const auto& r : rows)
      for (const auto& v : a.values) {
        auto row = r;
        row.push_back(v);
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

}  // namespace

int run_sweep(const SweepOptions& o) {
  toml::table sweep;
  try {
    sweep = toml::parse_file(o.path);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(o.path + ": TOML syntax error: " + std::string(e.description()));
  } catch (const std::exception&) {
    throw std::invalid_argument(o.path + ": sweep file not found or unreadable");
  }
  for (auto&& [k, v] : sweep) {
    const std::string key(k.str());
    if (key != "scene" && key != "engine" && key != "output" && key != "processes" && key != "model" && key != "grid")
      throw std::invalid_argument("unknown key " + key + " in " + o.path +
                                  " (allowed: scene, engine, output, processes, model, grid)");
  }
  const std::filesystem::path base_dir = std::filesystem::path(o.path).parent_path();
  const auto scene_rel = sweep["scene"].value<std::string>();
  if (!scene_rel) throw std::invalid_argument(o.path + ": scene: missing (path of the base scene)");
  const std::string scene_path = (base_dir / *scene_rel).string();
  const std::string engine = sweep["engine"].value_or<std::string>("continuum");
  if (engine != "continuum" && engine != "dem")
    throw std::invalid_argument("engine = \"" + engine + "\": allowed continuum or dem");
  const std::filesystem::path out = base_dir / sweep["output"].value_or<std::string>("sweep");
  const long processes = sweep["processes"].value_or<long>(1);
  if (processes < 1 || processes > 256)
    throw std::invalid_argument("processes = " + std::to_string(processes) + ": allowed range [1, 256]");
  const toml::table* grid = sweep["grid"].as_table();
  if (!grid || grid->empty()) throw std::invalid_argument(o.path + ": [grid] is missing or empty");
  std::vector<Axis> axes;
  for (auto&& [k, v] : *grid) {
    Axis a{std::string(k.str()), {}};
    const toml::array* arr = v.as_array();
    if (!arr || arr->empty()) throw std::invalid_argument("grid." + a.key + ": expected a non-empty list");
    for (const auto& item : *arr) a.values.push_back(value_text(item));
    axes.push_back(std::move(a));
  }
  std::filesystem::create_directories(out);
  const auto rows = product(axes);
  // Validate every scene before running any.
  std::vector<std::vector<std::string>> sets;
  for (const auto& row : rows) {
    std::vector<std::string> s;
    for (std::size_t k = 0; k < axes.size(); ++k) s.push_back(axes[k].key + "=" + row[k]);
    load_scene(scene_path, s);
    sets.push_back(std::move(s));
  }
  auto name_of = [&](std::size_t i) { return "scene" + std::to_string(i); };
  std::ostringstream table;
  table << "name";
  for (const auto& a : axes) table << "," << a.key;
  table << ",state,inertial_number,friction,porosity,wall_velocity,thickness,cpu_seconds\n";
  if (engine == "continuum") {
    const auto model_name = sweep["model"].value<std::string>();
    std::optional<continuum::ModelKind> kind;
    if (model_name) {
      if (*model_name == "local")
        kind = continuum::ModelKind::local;
      else if (*model_name == "ngf")
        kind = continuum::ModelKind::ngf;
      else if (*model_name == "localizing")
        kind = continuum::ModelKind::localizing;
      else if (*model_name == "auto")
        kind = continuum::ModelKind::automatic;
      else
        throw std::invalid_argument("model = \"" + *model_name + "\": allowed local, ngf, localizing, auto");
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Scene scene = load_scene(scene_path, sets[i]);
      const ContinuumRun r = run_continuum(scene, kind, false);
      table << name_of(i);
      for (const auto& v : rows[i]) table << "," << v;
      table << "," << r.state << "," << r.profile.inertial_number << "," << r.profile.friction << "," << r.porosity
            << "," << r.profile.wall_velocity << "," << r.profile.thickness << "," << r.cpu_seconds << "\n";
    }
  } else {
    // A pool of worker processes; finished scenes are skipped.
    std::vector<std::size_t> pending;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (!std::filesystem::exists(out / (name_of(i) + ".done"))) pending.push_back(i);
    std::map<pid_t, std::size_t> running;
    std::size_t next = 0;
    int failures = 0;
    while (next < pending.size() || !running.empty()) {
      while (next < pending.size() && static_cast<long>(running.size()) < processes) {
        const std::size_t i = pending[next++];
        std::vector<std::string> args{o.self,     "dem",    scene_path, "-o", (out / (name_of(i) + ".h5")).string(),
                                      "--resume", "--quiet"};
        for (const auto& s : sets[i]) args.insert(args.end(), {"--set", s});
        const pid_t pid = fork();
        if (pid == 0) {
          std::vector<char*> argv;
          for (auto& a : args) argv.push_back(a.data());
          argv.push_back(nullptr);
          execv(o.self.c_str(), argv.data());
          _exit(127);
        }
        if (pid < 0) throw std::runtime_error("sweep: fork failed");
        running[pid] = i;
        if (!o.quiet)
          std::fprintf(stderr, "sweep: started %s (%zu of %zu)\n", name_of(i).c_str(), next, pending.size());
      }
      int status = 0;
      const pid_t done = wait(&status);
      if (done < 0) break;
      const std::size_t i = running[done];
      running.erase(done);
      if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
        std::ofstream(out / (name_of(i) + ".done")) << "ok\n";
      } else {
        ++failures;
        std::fprintf(stderr, "sweep: %s failed (status %d); rerun the sweep to resume it\n", name_of(i).c_str(),
                     status);
      }
    }
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto path = out / (name_of(i) + ".h5");
      table << name_of(i);
      for (const auto& v : rows[i]) table << "," << v;
      if (!std::filesystem::exists(path)) {
        table << ",missing,,,,,,\n";
        continue;
      }
      const ResultFile r = read_result(path.string());
      table << "," << r.state << "," << r.get("inertial_number") << "," << r.get("friction") << "," << r.get("porosity")
            << "," << r.get("wall_velocity") << "," << r.get("thickness") << "," << r.get("cpu_seconds") << "\n";
    }
    if (failures) {
      io::write_file_atomically((out / "table.csv").string(), table.str());
      std::printf("sweep %s: %zu scenes, %d failed\n", o.path.c_str(), rows.size(), failures);
      return 1;
    }
  }
  io::write_file_atomically((out / "table.csv").string(), table.str());
  std::printf("sweep %s: %zu scenes (%s) -> %s\n", o.path.c_str(), rows.size(), engine.c_str(),
              (out / "table.csv").c_str());
  return 0;
}

}  // namespace gouge

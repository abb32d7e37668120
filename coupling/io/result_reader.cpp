#include "coupling/io/result_reader.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "coupling/io/hdf5_io.hpp"

namespace gouge {

double ResultFile::get(const std::string& key) const {
  const auto it = summary.find(key);
  if (it == summary.end()) throw std::invalid_argument(path + ": /summary has no attribute " + key);
  return it->second;
}

namespace {
ResultFile read_layout(const std::string& path);
}

namespace {
/// HDF5 1.10's reader crashes on some damaged files (fuzzing found a SEGV and a use-after-free
/// inside its attribute code). A file from another tool is therefore read once in a child
/// process first: if the library crashes there, the file is refused by name instead of taking
/// gouge down.
void survive_in_child(const std::string& path) {
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child < 0) return;  // no child: read directly
  if (child == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 2);
    try {
      read_layout(path);
    } catch (...) {
    }
    ::_exit(0);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  // The child exits 0 whatever the reader says; anything else is the library failing (a
  // signal, or a crash handler that exits with a code of its own, as sanitizers do).
  if (WIFSIGNALED(status))
    throw std::invalid_argument(path + ": a damaged HDF5 file (the HDF5 library crashed reading it, signal " +
                                std::to_string(WTERMSIG(status)) + ")");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::invalid_argument(path + ": a damaged HDF5 file (the HDF5 library failed reading it, status " +
                                std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
}
}  // namespace

ResultFile read_result(const std::string& path) {
  // Every failure names the file and the object (docs/result_layout.md lists what is needed).
  try {
    survive_in_child(path);
    return read_layout(path);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind(path, 0) == 0) throw;
    throw std::invalid_argument(path + ": " + what + " (see docs/result_layout.md)");
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(path + ": " + e.what() + " (see docs/result_layout.md)");
  }
}

namespace {

/// Names of the 1D numeric datasets directly under a group (others, such as 2D snapshots, are
/// read by name where they are needed).
std::vector<std::string> one_dimensional_datasets(hid_t file, const std::string& group) {
  using namespace io;
  H5Handle g = open_group(file, group);
  std::vector<std::string> names, out;
  hsize_t position = 0;
  const herr_t listed = H5Literate(
      g, H5_INDEX_NAME, H5_ITER_NATIVE, &position,
      [](hid_t, const char* name, const H5L_info_t*, void* all) -> herr_t {
        static_cast<std::vector<std::string>*>(all)->emplace_back(name);
        return 0;
      },
      &names);
  if (listed < 0) throw std::invalid_argument("/" + group + ": its members cannot be listed");
  for (const std::string& name : names) {
    H5O_info_t info;
    if (H5Oget_info_by_name2(g, name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0 || info.type != H5O_TYPE_DATASET)
      continue;
    H5Handle set(check(H5Dopen2(g, name.c_str(), H5P_DEFAULT), "H5Dopen2(" + name + ")"));
    H5Handle space(check(H5Dget_space(set), "H5Dget_space"));
    H5Handle type(check(H5Dget_type(set), "H5Dget_type"));
    const H5T_class_t kind = H5Tget_class(type);
    if (H5Sget_simple_extent_ndims(space) == 1 && (kind == H5T_FLOAT || kind == H5T_INTEGER)) out.push_back(name);
  }
  return out;
}

ResultFile read_layout(const std::string& path) {
  using namespace io;
  ResultFile r;
  r.path = path;
  H5Handle file = open_file(path);
  if (!has_object(file, "/scene") || !has_object(file, "/summary") || !has_object(file, "/profiles"))
    throw std::invalid_argument(path + ": not a gouge result file (needs /scene, /summary, /profiles)");
  H5Handle scene = open_group(file, "scene");
  r.scene_toml = read_string_attribute(scene, "toml");
  r.engine = has_attribute(scene, "engine") ? read_string_attribute(scene, "engine") : "dem";
  try {
    r.scene = parse_scene(r.scene_toml, {}, path + ":/scene");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": its stored scene is not valid: " + e.what());
  }
  H5Handle summary = open_group(file, "summary");
  r.state = read_string_attribute(summary, "state");
  // Attribute names by iteration, then each read by name (H5Aopen_idx on a damaged attribute
  // table crashed inside HDF5 1.10 under fuzzing).
  std::vector<std::string> names;
  hsize_t position = 0;
  const herr_t listed = H5Aiterate2(
      summary, H5_INDEX_NAME, H5_ITER_NATIVE, &position,
      [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(name);
        return 0;
      },
      &names);
  if (listed < 0) throw std::invalid_argument("/summary: its attributes cannot be listed");
  for (const std::string& name : names) {
    H5Handle attr(check(H5Aopen(summary, name.c_str(), H5P_DEFAULT), "H5Aopen(" + name + ")"));
    H5Handle type(check(H5Aget_type(attr), "H5Aget_type"));
    const H5T_class_t kind = H5Tget_class(type);
    if (kind == H5T_FLOAT || kind == H5T_INTEGER) r.summary[name] = read_double_attribute(summary, name);
    if (kind == H5T_STRING) r.text[name] = read_string_attribute(summary, name);
  }
  for (const char* group : {"profiles", "series"}) {
    if (!has_object(file, std::string("/") + group)) continue;
    auto& into = std::string(group) == "profiles" ? r.profiles : r.series;
    for (const std::string& name : one_dimensional_datasets(file, group))
      into[name] = read_dataset(file, std::string("/") + group + "/" + name);
  }
  r.y = read_dataset(file, "/profiles/y");
  r.velocity_x = read_dataset(file, "/profiles/velocity_x");
  r.shear_rate = read_dataset(file, "/profiles/shear_rate");
  r.porosity = read_dataset(file, "/profiles/porosity");
  if (has_object(file, "/profiles/velocity_x_err")) r.velocity_x_err = read_dataset(file, "/profiles/velocity_x_err");
  if (has_object(file, "/snapshots/velocity_x")) {
    r.snapshot_velocity = read_dataset_2d(file, "/snapshots/velocity_x");
    r.snapshot_porosity = read_dataset_2d(file, "/snapshots/porosity");
    if (has_object(file, "/snapshots/time")) r.snapshot_time = read_dataset(file, "/snapshots/time");
  }
  for (const char* required :
       {"inertial_number", "friction", "porosity", "normal_stress", "wall_velocity", "thickness"})
    if (!r.summary.count(required))
      throw std::invalid_argument(path + ": /summary has no attribute " + std::string(required) +
                                  " (required; see docs/result_layout.md)");
  return r;
}

}  // namespace

}  // namespace gouge

#include "coupling/io/result_layout.hpp"

#include "coupling/io/hdf5_io.hpp"
#include "coupling/io/version.hpp"

namespace gouge::io {

void write_scene_group(hid_t file, const std::string& scene_toml, const std::string& engine) {
  H5Handle g = create_group(file, "scene");
  write_attribute(g, "toml", scene_toml);
  write_attribute(g, "gouge_version", version());
  write_attribute(g, "created", now_iso8601());
  write_attribute(g, "engine", engine);
}

}  // namespace gouge::io

#pragma once
// Pieces of the result-file layout shared by the DEM and continuum writers.
#include <hdf5.h>

#include <string>

namespace gouge::io {

/// /scene with attributes toml (the effective scene), gouge_version, created, engine.
void write_scene_group(hid_t file, const std::string& scene_toml, const std::string& engine);

}  // namespace gouge::io

// Fuzz target: the fit-file reader (`--laws FIT.toml`). The input is written to a file of the
// process's own and applied to a default scene; refusals must be std::invalid_argument.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "coupling/io/scene_file.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gouge::fuzzing::write_input(data, size, "fit.toml");
  gouge::Scene scene = gouge::parse_scene("");
  try {
    gouge::apply_fit_file(scene, path);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

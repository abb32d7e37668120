// Fuzz target: the HDF5 result reader behind fit, compare and plot. Refusals must be
// std::invalid_argument naming the file.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "coupling/io/result_reader.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gouge::fuzzing::write_input(data, size, "result.h5");
  try {
    gouge::read_result(path);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).find(path) == std::string::npos) std::abort();  // must name the file
  }
  return 0;
}

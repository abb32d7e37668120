// Fuzz target: the checkpoint and sample readers (`--resume`, the sample cache). Damaged or
// foreign files must be refused with std::runtime_error; nothing else may happen.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "coupling/io/checkpoint.hpp"
#include "fuzz_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = gouge::fuzzing::write_input(data, size, "run.ckpt");
  std::string toml;
  try {
    gouge::io::load_checkpoint(path, toml, 1);
  } catch (const std::runtime_error&) {
  }
  try {
    gouge::io::load_sample(path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}

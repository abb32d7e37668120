#pragma once
// The fuzz input as a file in a folder of the process's own (the readers take paths).
#include <stdlib.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace gouge::fuzzing {

inline std::string write_input(const std::uint8_t* data, std::size_t size, const std::string& name) {
  static const std::string dir = [] {
    std::string pattern = "/tmp/gouge-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    return pattern;
  }();
  const std::string path = dir + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
  return path;
}

}  // namespace gouge::fuzzing

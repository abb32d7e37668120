#pragma once
// A temporary folder of the test process's own (mkdtemp), removed at exit: tests never share a
// fixed name under /tmp, so parallel runs and other users cannot collide.
#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace gouge::testing {

inline const std::filesystem::path& own_temp_dir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      std::string pattern = (std::filesystem::temp_directory_path() / "gouge-test-XXXXXX").string();
      if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
      path = pattern;
    }
    ~Dir() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// A path for `name` inside the process's own temporary folder.
inline std::string temp_file(const std::string& name) { return (own_temp_dir() / name).string(); }

}  // namespace gouge::testing

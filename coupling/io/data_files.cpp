#include "coupling/io/data_files.hpp"

#include <filesystem>
#include <system_error>

namespace gouge::io {

std::string data_file(const std::string& name, const std::string& source_relative) {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::canonical("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "gouge" / name;
    if (std::filesystem::exists(installed, error)) return installed.string();
  }
  return (std::filesystem::path(GOUGE_SOURCE_DIR) / source_relative).string();
}

}  // namespace gouge::io

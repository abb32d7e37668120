#pragma once
// Files replaced whole or not at all: the bytes go to a temporary file in the same folder, which
// is synced and renamed over the target. A failed write (a full disk, say) leaves the previous
// file as it was and no temporary file behind, and throws naming the target.
#include <string>

namespace gouge::io {

/// Throws std::runtime_error "PATH: cannot be written (REASON)" on any failure of open, write,
/// fsync, close or rename.
void write_file_atomically(const std::string& path, const std::string& data);

}  // namespace gouge::io

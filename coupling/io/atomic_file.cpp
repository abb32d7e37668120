#include "coupling/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace gouge::io {

namespace {
[[noreturn]] void fail(const std::string& path, const std::string& tmp, const char* step, int error) {
  ::unlink(tmp.c_str());
  throw std::runtime_error(path + ": cannot be written (" + step + ": " + std::strerror(error) +
                           "); the previous file, if any, is unchanged");
}
}  // namespace

void write_file_atomically(const std::string& path, const std::string& data) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) fail(path, tmp, "open", errno);
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t w = ::write(fd, data.data() + done, data.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) {
      const int error = errno;
      ::close(fd);
      fail(path, tmp, "write", error);
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    fail(path, tmp, "fsync", error);
  }
  if (::close(fd) != 0) fail(path, tmp, "close", errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(path, tmp, "rename", errno);
}

}  // namespace gouge::io

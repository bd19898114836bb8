#include "rover/common/file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "rover/common/format.hpp"

namespace rover {

Result<std::string> ReadFile(const std::string& path) {
  const auto failed = [&path](int error) {
    return Status(
        error == ENOENT ? StatusCode::kNotFound : StatusCode::kIoError,
        fmt::format("{}: {} ({})", path, error == ENOENT ? "missing" : "unreadable", std::strerror(error)));
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return failed(errno);
  std::string bytes;
  char buffer[64 * 1024];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd);
      return failed(error);
    }
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return bytes;
}

namespace {

// The temporary file is gone whatever happened, so a failed write leaves nothing behind.
Status Failed(const std::string& tmp, int fd, std::string message) {
  if (fd >= 0) ::close(fd);
  ::unlink(tmp.c_str());
  return Status(StatusCode::kIoError, std::move(message));
}

}  // namespace

Status WriteFileAtomically(const std::string& path, std::string_view bytes, mode_t mode) {
  const std::string tmp = path + ".tmp";
  // A new file of our own: a stale temporary (or a symlink planted in its place) is
  // removed, never followed, and the open fails if one reappears in between.
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
  if (fd < 0)
    return Status(StatusCode::kIoError, fmt::format("{}: cannot create ({})", tmp, std::strerror(errno)));
  // O_CREAT's mode is filtered by the umask; this is not.
  if (::fchmod(fd, mode) != 0) {
    return Failed(tmp, fd, fmt::format("{}: cannot set mode {:o} ({})", tmp, mode, std::strerror(errno)));
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return Failed(tmp, fd, fmt::format("{}: write failed ({})", tmp, std::strerror(errno)));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0)
    return Failed(tmp, fd, fmt::format("{}: write failed ({})", tmp, std::strerror(errno)));
  if (::close(fd) != 0)
    return Failed(tmp, -1, fmt::format("{}: write failed ({})", tmp, std::strerror(errno)));
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    return Failed(tmp, -1, fmt::format("cannot rename {} to {} ({})", tmp, path, std::strerror(errno)));
  }
  return Status::Ok();
}

Status WriteFileAtomically(const std::string& path, const std::vector<std::uint8_t>& bytes, mode_t mode) {
  return WriteFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), mode);
}

}  // namespace rover

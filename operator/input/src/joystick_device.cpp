// The one joystick file that touches the OS: opening /dev/input/js* non-blocking.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "rover/input/joystick.hpp"

namespace rover::input {

Result<std::unique_ptr<JoystickDevice>> JoystickDevice::Open(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    return Status(error == ENOENT ? StatusCode::kNotFound : StatusCode::kUnavailable,
                  path + ": " + std::strerror(error));
  }
  return std::unique_ptr<JoystickDevice>(new JoystickDevice(fd));
}

JoystickDevice::~JoystickDevice() {
  if (fd_ >= 0) ::close(fd_);
}

long JoystickDevice::Read(uint8_t* data, std::size_t size) {
  if (fd_ < 0) return -1;
  const ssize_t n = ::read(fd_, data, size);
  if (n > 0) return static_cast<long>(n);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return 0;
  // n == 0 or ENODEV: the device went away.
  return -1;
}

}  // namespace rover::input

// The one joystick file that touches the OS: opening /dev/input/js* non-blocking.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "rover/input/joystick.hpp"

namespace rover::input {

JoystickDevice::JoystickDevice(const char* path) {
  if (path == nullptr) {
    std::snprintf(error_, sizeof error_, "no joystick path");
    return;
  }
  fd_ = ::open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) std::snprintf(error_, sizeof error_, "%s: %s", path, std::strerror(errno));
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

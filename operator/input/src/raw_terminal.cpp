// termios raw mode. Kept apart from the pure teleop logic: this is the only
// input source file that touches a file descriptor's terminal state.
#include "rover/input/raw_terminal.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

namespace rover::input {

static_assert(sizeof(termios) <= 128, "RawTerminal::saved_ too small for struct termios");

Result<std::unique_ptr<RawTerminal>> RawTerminal::Open(int fd) {
  termios saved{};
  if (::isatty(fd) == 0)
    return Status(StatusCode::kUnavailable, "not a terminal (fd " + std::to_string(fd) + ")");
  if (::tcgetattr(fd, &saved) != 0)
    return Status(StatusCode::kUnavailable, std::string("tcgetattr: ") + std::strerror(errno));
  std::unique_ptr<RawTerminal> terminal(new RawTerminal(fd));
  std::memcpy(terminal->saved_, &saved, sizeof saved);
  termios raw = saved;
  // Non-canonical, no echo; keep ISIG (Ctrl-C -> SIGINT) and output processing
  // so the app's log lines still end with a carriage return in tmux/ssh.
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
  raw.c_iflag &= ~static_cast<tcflag_t>(IXON | ICRNL);
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  if (::tcsetattr(fd, TCSANOW, &raw) != 0) {
    // Nothing changed: the destructor's restore would be harmless, but skip it.
    terminal->fd_ = -1;
    return Status(StatusCode::kUnavailable, std::string("tcsetattr: ") + std::strerror(errno));
  }
  return terminal;
}

RawTerminal::~RawTerminal() {
  if (fd_ < 0) return;
  termios saved{};
  std::memcpy(&saved, saved_, sizeof saved);
  // TCSAFLUSH drops unread keys so they do not leak into the shell prompt.
  (void)::tcsetattr(fd_, TCSAFLUSH, &saved);
}

std::optional<char> RawTerminal::ReadKey() const {
  char c = 0;
  if (::read(fd_, &c, 1) == 1) return c;
  return std::nullopt;
}

std::optional<char> RawTerminal::WaitKey(double timeout_s) const {
  pollfd pfd{fd_, POLLIN, 0};
  const int timeout_ms =
      std::isfinite(timeout_s) && timeout_s > 0.0 ? static_cast<int>(timeout_s * 1000.0) : 0;
  if (::poll(&pfd, 1, timeout_ms) <= 0) return std::nullopt;
  return ReadKey();
}

}  // namespace rover::input

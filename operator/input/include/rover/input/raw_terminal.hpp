#pragma once
// RAII raw mode for a terminal (termios), so the keyboard teleop reads single
// key presses without Enter and without echo. Works over ssh and inside tmux
// (both are ordinary ttys). The previous settings are restored on destruction,
// including when the app unwinds on an error.
#include <memory>
#include <optional>
#include <string>

#include "rover/common/status.hpp"

namespace rover::input {

class RawTerminal {
 public:
  /// Puts fd (default stdin) in non-canonical, no-echo mode until the object is
  /// destroyed; reads return at once (VMIN = 0, VTIME = 0). ISIG stays on so Ctrl-C
  /// still raises SIGINT. kUnavailable, changing nothing, when fd is not a terminal
  /// or its mode cannot be set.
  [[nodiscard]] static Result<std::unique_ptr<RawTerminal>> Open(int fd = 0);
  ~RawTerminal();
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

  /// Reads one pending byte without blocking; empty if none is waiting.
  [[nodiscard]] std::optional<char> ReadKey() const;
  /// Waits up to timeout_s for a byte (poll(2)); empty on timeout or error.
  [[nodiscard]] std::optional<char> WaitKey(double timeout_s) const;

 private:
  explicit RawTerminal(int fd) : fd_(fd) {}
  int fd_;
  alignas(8) unsigned char saved_[128];  ///< struct termios, kept opaque to the header
};

}  // namespace rover::input

#pragma once
// RAII raw mode for a terminal (termios), so the keyboard teleop reads single
// key presses without Enter and without echo. Works over ssh and inside tmux
// (both are ordinary ttys). The previous settings are restored on destruction,
// including when the app unwinds on an error.
#include <optional>
#include <string>

namespace rover::input {

class RawTerminal {
 public:
  /// Puts fd (default stdin) in non-canonical, no-echo mode; reads return at
  /// once (VMIN = 0, VTIME = 0). ISIG stays on so Ctrl-C still raises SIGINT.
  /// Check ok(): it fails (and changes nothing) when fd is not a terminal.
  explicit RawTerminal(int fd = 0);
  ~RawTerminal();
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

  [[nodiscard]] bool ok() const { return active_; }
  [[nodiscard]] const std::string& error() const { return error_; }

  /// Reads one pending byte without blocking; empty if none is waiting.
  [[nodiscard]] std::optional<char> ReadKey() const;
  /// Waits up to timeout_s for a byte (poll(2)); empty on timeout or error.
  [[nodiscard]] std::optional<char> WaitKey(double timeout_s) const;

 private:
  int fd_;
  bool active_ = false;
  std::string error_;
  alignas(8) unsigned char saved_[128];  ///< struct termios, kept opaque to the header
};

}  // namespace rover::input

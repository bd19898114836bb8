#pragma once
// Linux joystick API (/dev/input/js*, <linux/joystick.h>): decoding of the
// 8-byte struct js_event records and the mapping from axes to a body twist
// behind a deadman button. Decoding reads from a ByteStream so tests feed bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rover/common/status.hpp"
#include "rover/input/command.hpp"

namespace rover::input {

/// One decoded js_event.
struct JoystickEvent {
  enum class Type : uint8_t { kButton, kAxis, kUnknown };
  uint32_t time_ms = 0;  ///< driver timestamp [ms], arbitrary origin
  int16_t value = 0;     ///< axis -32767..32767, button 0/1
  Type type = Type::kUnknown;
  uint8_t number = 0;  ///< axis or button index
  bool init = false;   ///< JS_EVENT_INIT: initial state sent on open, not a user action
};

/// Where joystick bytes come from (a device fd in the app, a buffer in tests).
class ByteStream {
 public:
  virtual ~ByteStream() = default;
  /// Reads up to size bytes without blocking. Returns the count (0 = nothing
  /// available now) or -1 when the stream failed or closed (device unplugged).
  virtual long Read(uint8_t* data, std::size_t size) = 0;
};

/// Reassembles js_event records from arbitrary byte chunks (a read may end in
/// the middle of a record).
class JoystickEventDecoder {
 public:
  static constexpr std::size_t kRecordBytes = 8;
  /// Appends bytes and returns every complete event they finish.
  std::vector<JoystickEvent> Feed(const uint8_t* data, std::size_t size);
  [[nodiscard]] std::size_t pending_bytes() const { return fill_; }

 private:
  std::array<uint8_t, kRecordBytes> partial_{};
  std::size_t fill_ = 0;
};

/// Axis index -1 = not mapped. scale is the twist at full deflection; the
/// driver reports stick up / left as negative, hence the default signs.
struct AxisMapping {
  int axis = -1;
  double scale = 0.0;
};

struct JoystickTeleopOptions {
  AxisMapping vx{1, -0.5};     ///< left stick vertical -> vx [m/s]
  AxisMapping wz{0, -1.0};     ///< left stick horizontal -> wz [rad/s] (left = +wz)
  AxisMapping vz{4, -0.1};     ///< right stick vertical -> vz [m/s]
  AxisMapping wy{-1, 0.0};     ///< pitch rate [rad/s], unmapped by default
  double deadzone = 0.1;       ///< fraction of full scale treated as 0, then rescaled
  int deadman_button = 4;      ///< must be held to drive (LB on common pads)
  int estop_button = 1;        ///< press engages the e-stop (-1 = none)
  int clear_estop_button = 7;  ///< press clears the e-stop (-1 = none)
};

/// Joystick state -> Command. The deadman must be pressed by the user after
/// the device opened: an INIT event reporting it already held does not count,
/// so a stuck or taped button cannot start the rover.
class JoystickTeleop {
 public:
  explicit JoystickTeleop(JoystickTeleopOptions options = {});

  void OnEvent(const JoystickEvent& event);
  /// Reads everything the stream has now; returns false once the stream
  /// failed (then the command is disabled zero until Reset()).
  bool Poll(ByteStream& stream);
  /// Forget all state (e.g. after reopening the device).
  void Reset();

  /// Twist from the axes while the deadman is held; disabled zero otherwise.
  [[nodiscard]] Command CurrentCommand() const;
  [[nodiscard]] EstopAction TakeEstopAction();
  [[nodiscard]] bool deadman_held() const { return deadman_held_; }
  [[nodiscard]] bool stream_failed() const { return failed_; }
  /// Normalized axis in [-1, 1] after the deadzone (0 for unknown axes).
  [[nodiscard]] double AxisValue(int axis) const;

 private:
  JoystickTeleopOptions options_;
  JoystickEventDecoder decoder_;
  std::array<int16_t, 256> axes_{};
  bool deadman_held_ = false;
  bool failed_ = false;
  EstopAction pending_estop_ = EstopAction::kNone;
};

/// A joystick device opened non-blocking (the app's ByteStream).
class JoystickDevice final : public ByteStream {
 public:
  /// Opens path (e.g. "/dev/input/js0") non-blocking. kNotFound when it does not
  /// exist, kUnavailable when it cannot be opened (permissions, busy), naming it.
  [[nodiscard]] static Result<std::unique_ptr<JoystickDevice>> Open(const std::string& path);
  ~JoystickDevice() override;
  JoystickDevice(const JoystickDevice&) = delete;
  JoystickDevice& operator=(const JoystickDevice&) = delete;
  long Read(uint8_t* data, std::size_t size) override;

 private:
  explicit JoystickDevice(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace rover::input

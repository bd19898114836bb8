#include "rover/input/joystick.hpp"

#include <linux/joystick.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace rover::input {

static_assert(sizeof(js_event) == JoystickEventDecoder::kRecordBytes,
              "struct js_event is 8 bytes on every Linux ABI");

std::vector<JoystickEvent> JoystickEventDecoder::Feed(const uint8_t* data, std::size_t size) {
  std::vector<JoystickEvent> events;
  if (data == nullptr) return events;
  for (std::size_t i = 0; i < size; ++i) {
    partial_[fill_++] = data[i];
    if (fill_ < kRecordBytes) continue;
    fill_ = 0;
    // The kernel writes js_event in native byte order; memcpy avoids aliasing.
    js_event raw{};
    std::memcpy(&raw, partial_.data(), sizeof raw);
    JoystickEvent event;
    event.time_ms = raw.time;
    event.value = raw.value;
    event.number = raw.number;
    event.init = (raw.type & JS_EVENT_INIT) != 0;
    const auto kind = static_cast<uint8_t>(raw.type & ~JS_EVENT_INIT);
    event.type = kind == JS_EVENT_BUTTON ? JoystickEvent::Type::kButton
                 : kind == JS_EVENT_AXIS ? JoystickEvent::Type::kAxis
                                         : JoystickEvent::Type::kUnknown;
    events.push_back(event);
  }
  return events;
}

JoystickTeleop::JoystickTeleop(JoystickTeleopOptions options) : options_(options) {}

void JoystickTeleop::OnEvent(const JoystickEvent& event) {
  const int number = event.number;
  if (event.type == JoystickEvent::Type::kAxis) {
    axes_[event.number] = event.value;
    return;
  }
  if (event.type != JoystickEvent::Type::kButton) return;
  const bool pressed = event.value != 0;
  if (number == options_.deadman_button) {
    // A held deadman only counts once the user pressed it after opening;
    // a release always counts (fail safe).
    if (!pressed || !event.init) deadman_held_ = pressed;
  }
  if (event.init || !pressed) return;  // actions on real presses only
  if (number == options_.estop_button) {
    pending_estop_ = EstopAction::kEngage;
  } else if (number == options_.clear_estop_button && pending_estop_ != EstopAction::kEngage) {
    // An engage not yet taken wins over a clear in the same poll.
    pending_estop_ = EstopAction::kClear;
  }
}

bool JoystickTeleop::Poll(ByteStream& stream) {
  if (failed_) return false;
  uint8_t buffer[8 * 32];
  for (int guard = 0; guard < 64; ++guard) {  // bounded: a flood cannot stall the app
    const long n = stream.Read(buffer, sizeof buffer);
    if (n < 0) {
      failed_ = true;
      deadman_held_ = false;
      return false;
    }
    if (n == 0) break;
    const auto count = std::min(static_cast<std::size_t>(n), sizeof buffer);
    for (const JoystickEvent& event : decoder_.Feed(buffer, count)) OnEvent(event);
  }
  return true;
}

void JoystickTeleop::Reset() {
  decoder_ = JoystickEventDecoder();
  axes_.fill(0);
  deadman_held_ = false;
  failed_ = false;
  pending_estop_ = EstopAction::kNone;
}

double JoystickTeleop::AxisValue(int axis) const {
  if (axis < 0 || axis >= static_cast<int>(axes_.size())) return 0.0;
  const double raw =
      std::clamp(static_cast<double>(axes_[static_cast<std::size_t>(axis)]) / 32767.0, -1.0, 1.0);
  const double deadzone = std::clamp(options_.deadzone, 0.0, 0.99);
  const double magnitude = std::abs(raw);
  if (magnitude <= deadzone) return 0.0;
  // Rescale so the output starts at 0 at the deadzone edge (no jump) and
  // still reaches 1 at full deflection.
  return std::copysign((magnitude - deadzone) / (1.0 - deadzone), raw);
}

Command JoystickTeleop::CurrentCommand() const {
  Command command;
  if (!deadman_held_ || failed_) return command;
  auto mapped = [&](const AxisMapping& m) {
    const double v = m.axis < 0 ? 0.0 : AxisValue(m.axis) * m.scale;
    return std::isfinite(v) ? v : 0.0;
  };
  command.enable = true;
  command.twist[model::kVx] = mapped(options_.vx);
  command.twist[model::kVz] = mapped(options_.vz);
  command.twist[model::kWy] = mapped(options_.wy);
  command.twist[model::kWz] = mapped(options_.wz);
  return command;
}

EstopAction JoystickTeleop::TakeEstopAction() {
  const EstopAction action = pending_estop_;
  pending_estop_ = EstopAction::kNone;
  return action;
}

}  // namespace rover::input

#pragma once
// The operator's e-stop output: the sequencing (EstopSequencer), the wire message
// and the write, whose result is checked. A sample that DDS did not take is an error
// the caller gets back and the operator sees in the log; it is never logged as sent.
#include <cstdint>
#include <functional>
#include <string>

#include "rover/common/status.hpp"
#include "rover/input/command.hpp"
#include "rover/operator/commands.hpp"
#include "rover_msgs.h"

namespace rover::op {

class EstopOutput {
 public:
  /// Takes one wire sample; false when DDS did not take it (dds::Writer::Write).
  using WriteFn = std::function<bool(const msg::EmergencyStop&)>;

  EstopOutput(std::string vehicle_id, std::string operator_id, int64_t start_wall_ns,
              double heartbeat_period_s, WriteFn write);

  /// A new engage or clear sample (kNone does nothing). kUnavailable when the write
  /// fails; the next request sends a new sample with a new seq.
  [[nodiscard]] Status Send(input::EstopAction action, const std::string& why, int64_t wall_ns,
                            int64_t mono_ns);
  /// Re-sends the current sample when a heartbeat is due. A failed heartbeat is
  /// logged once until one goes out again, and returned.
  [[nodiscard]] Status Heartbeat(int64_t mono_ns);

  [[nodiscard]] uint64_t failed_writes() const { return failed_writes_; }

 private:
  std::string vehicle_id_;
  std::string operator_id_;
  EstopSequencer sequencer_;
  WriteFn write_;
  msg::EmergencyStop msg_;
  bool heartbeat_failing_ = false;
  uint64_t failed_writes_ = 0;
};

}  // namespace rover::op

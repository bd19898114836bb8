#include "rover/operator/estop_output.hpp"

#include <utility>

#include "rover/common/format.hpp"
#include "rover/common/log.hpp"
#include "rover/operator/convert.hpp"

namespace rover::op {

EstopOutput::EstopOutput(std::string vehicle_id, std::string operator_id, int64_t start_wall_ns,
                         double heartbeat_period_s, WriteFn write)
    : vehicle_id_(std::move(vehicle_id)),
      operator_id_(std::move(operator_id)),
      sequencer_(start_wall_ns, heartbeat_period_s),
      write_(std::move(write)) {}

Status EstopOutput::Send(input::EstopAction action, const std::string& why, int64_t wall_ns,
                         int64_t mono_ns) {
  if (action == input::EstopAction::kNone) return Status::Ok();
  const bool engage = action == input::EstopAction::kEngage;
  const auto e = engage ? sequencer_.Engage(wall_ns, mono_ns, why) : sequencer_.Clear(wall_ns, mono_ns, why);
  ToIdl(e, vehicle_id_, operator_id_, &msg_);
  const char* what = engage ? "ENGAGE" : "CLEAR";
  if (!write_(msg_)) {
    ++failed_writes_;
    Status failed(StatusCode::kUnavailable,
                  fmt::format("e-stop {} to '{}' (seq {}) NOT sent: DDS did not take the sample", what,
                              vehicle_id_, e.seq));
    ROVER_LOG_ERROR("{} ({})", failed.message(), why);
    return failed;
  }
  ROVER_LOG_WARN("e-stop {} sent to '{}' (seq {}): {}", what, vehicle_id_, e.seq, why);
  return Status::Ok();
}

Status EstopOutput::Heartbeat(int64_t mono_ns) {
  const auto hb = sequencer_.Heartbeat(mono_ns);
  if (!hb) return Status::Ok();
  ToIdl(*hb, vehicle_id_, operator_id_, &msg_);
  if (write_(msg_)) {
    if (heartbeat_failing_)
      ROVER_LOG_INFO("e-stop heartbeat to '{}' sent again (seq {})", vehicle_id_, hb->seq);
    heartbeat_failing_ = false;
    return Status::Ok();
  }
  ++failed_writes_;
  Status failed(StatusCode::kUnavailable,
                fmt::format("e-stop heartbeat to '{}' (seq {}, {}) NOT sent: DDS did not take the sample",
                            vehicle_id_, hb->seq, hb->engaged ? "engaged" : "clear"));
  if (!heartbeat_failing_) ROVER_LOG_ERROR("{}", failed.message());
  heartbeat_failing_ = true;
  return failed;
}

}  // namespace rover::op

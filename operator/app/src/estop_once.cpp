#include <chrono>
#include <cmath>

#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/idl/topics.hpp"
#include "rover/operator/commands.hpp"
#include "rover/operator/convert.hpp"
#include "rover_msgsPubSubTypes.h"
#include "run.hpp"

namespace rover::op::app {

int RunEstopOnce(const OperatorConfig& config, const Options& options, bool engage) {
  const auto& clock = rover::SystemClock::Instance();
  auto participant = CreateOperatorParticipant(config, options);
  if (!participant.ok()) {
    ROVER_LOG_ERROR("DDS: {}", participant.status().message());
    return 1;
  }
  auto created = rover::dds::Writer<msg::EmergencyStopPubSubType>::Create(**participant, topics::kEstop);
  if (!created.ok()) {
    ROVER_LOG_ERROR("DDS: {}", created.status().message());
    return 1;
  }
  const auto writer = std::move(created).value();
  const auto timeout = std::chrono::milliseconds(rover::SToNs(config.estop.ack_timeout_s) / 1'000'000);
  if (!writer->WaitForReaders(1, timeout)) {
    ROVER_LOG_ERROR("no reader of {} within {} s: is vehicle '{}' running on this domain?",
                    topics::kEstop.name, config.estop.ack_timeout_s, config.vehicle_id);
    return 1;
  }
  EstopSequencer sequencer(clock.WallNs(), config.estop.heartbeat_period_s);
  const std::string reason =
      options.reason.empty() ? (engage ? "operator --estop" : "operator --clear-estop") : options.reason;
  const auto e = engage ? sequencer.Engage(clock.WallNs(), clock.MonotonicNs(), reason)
                        : sequencer.Clear(clock.WallNs(), clock.MonotonicNs(), reason);
  msg::EmergencyStop sample;
  ToIdl(e, config.vehicle_id, config.operator_id, &sample);
  if (!writer->Write(sample)) {
    ROVER_LOG_ERROR("DDS refused the e-stop sample");
    return 1;
  }
  const auto ack_ms = static_cast<int64_t>(std::ceil(config.estop.ack_timeout_s * 1000.0));
  if (!writer->WaitForAcknowledgments(std::chrono::milliseconds(ack_ms))) {
    ROVER_LOG_ERROR("e-stop {} for '{}' sent but not acknowledged within {} s", engage ? "engage" : "clear",
                    config.vehicle_id, config.estop.ack_timeout_s);
    return 1;
  }
  ROVER_LOG_INFO("e-stop {} for '{}' acknowledged (seq {})", engage ? "ENGAGE" : "clear", config.vehicle_id,
                 e.seq);
  return 0;
}

}  // namespace rover::op::app

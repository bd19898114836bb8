#include <chrono>
#include <cstdio>
#include <mutex>
#include <thread>

#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/idl/topics.hpp"
#include "rover/operator/convert.hpp"
#include "rover/operator/vehicle_directory.hpp"
#include "rover_msgsPubSubTypes.h"
#include "run.hpp"

namespace rover::op::app {

int RunList(const OperatorConfig& config, const Options& options) {
  const auto& clock = rover::SystemClock::Instance();
  auto participant = CreateOperatorParticipant(config, options);
  if (!participant.ok()) {
    ROVER_LOG_ERROR("DDS: {}", participant.status().message());
    return 1;
  }
  std::mutex mutex;
  VehicleDirectory directory;
  const auto& state_topic = config.link.decimated_state ? topics::kStateDecimated : topics::kState;
  auto state = rover::dds::Reader<msg::VehicleStatePubSubType>::Create(
      **participant, state_topic, [&](const msg::VehicleState& s, const rover::dds::SampleMeta&) {
        const int64_t now = clock.MonotonicNs();
        std::lock_guard<std::mutex> lock(mutex);
        directory.OnState(s.vehicle_id(), ModeText(s.mode()), s.mode_detail(), now);
      });
  auto description = rover::dds::Reader<msg::VehicleDescriptionPubSubType>::Create(
      **participant, topics::kDescription,
      [&](const msg::VehicleDescription& d, const rover::dds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(mutex);
        directory.OnDescription(d.vehicle_id(), d.plant(), d.terrain_name());
      });
  if (!state.ok() || !description.ok()) {
    ROVER_LOG_ERROR("DDS: {}", (!state.ok() ? state.status() : description.status()).message());
    return 1;
  }
  const int64_t end = clock.MonotonicNs() + rover::SToNs(options.list_s);
  while (!g_stop.load() && clock.MonotonicNs() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::vector<VehicleRow> rows;
  {
    std::lock_guard<std::mutex> lock(mutex);
    rows = directory.Rows(clock.MonotonicNs());
  }
  if (rows.empty()) {
    std::fprintf(stderr, "rover-operator: no vehicle heard on %s within %.1f s\n",
                 std::string(state_topic.name).c_str(), options.list_s);
    return 0;
  }
  std::fputs(FormatVehicleTable(rows).c_str(), stdout);
  return 0;
}

}  // namespace rover::op::app

// A minimal command publisher for multi-process tests: sends BodyTwistCommand on
// rt/rover/cmd at a steady rate, like an operator, until killed or --duration.
// seq starts at the wall clock in microseconds, so a restarted commander's
// samples are newer than anything it sent before (as rover-operator does).
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>

#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/cli.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Test commander: publishes BodyTwistCommand at a steady rate", "test_commander"};
  std::string vehicle_id = "rover1";
  double vx = 0.3, wz = 0.0, rate_hz = 50.0, duration_s = 0.0;
  bool enable = true;
  bool estop = false, clear_estop = false;
  rover::dds::DdsCliOptions dds;
  app.add_option("--vehicle-id", vehicle_id);
  app.add_option("--vx", vx, "[m/s]");
  app.add_option("--wz", wz, "[rad/s]");
  app.add_option("--rate", rate_hz, "[Hz]");
  app.add_option("--duration", duration_s, "[s], 0 = until killed");
  app.add_flag("!--disable", enable, "send enable = false");
  app.add_flag("--estop", estop, "send one e-stop engage and exit");
  app.add_flag("--clear-estop", clear_estop, "send one e-stop clear and exit");
  rover::dds::AddDdsOptions(app, &dds);
  if (const int code = rover::dds::ParseCommandLine(app, argc, argv); code >= 0) return code;
  rover::log::Init("test_commander");
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);

  auto participant_created =
      rover::dds::Participant::Create(rover::dds::ToParticipantOptions(dds, "test_commander"));
  if (!participant_created.ok()) {
    ROVER_LOG_ERROR("{}", participant_created.status().message());
    return 1;
  }
  auto participant = std::move(participant_created).value();
  const auto& clock = rover::SystemClock::Instance();
  if (estop || clear_estop) {
    auto writer_created =
        rover::dds::Writer<rover::msg::EmergencyStopPubSubType>::Create(*participant, rover::topics::kEstop);
    if (!writer_created.ok()) return 1;
    auto writer = std::move(writer_created).value();
    writer->WaitForReaders(1, std::chrono::seconds(10));
    rover::msg::EmergencyStop e;
    e.vehicle_id(vehicle_id);
    e.stamp_ns(clock.WallNs());
    e.seq(static_cast<uint64_t>(clock.WallNs() / 1000));
    e.operator_id("test_commander");
    e.engaged(estop);
    e.reason(estop ? "test" : "test clear");
    writer->Write(e);
    writer->native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    return 0;
  }
  auto cmd_writer_created = rover::dds::Writer<rover::msg::BodyTwistCommandPubSubType>::Create(
      *participant, rover::topics::kRoverCmd);
  if (!cmd_writer_created.ok()) {
    ROVER_LOG_ERROR("{}", cmd_writer_created.status().message());
    return 1;
  }
  auto writer = std::move(cmd_writer_created).value();
  uint64_t seq = static_cast<uint64_t>(clock.WallNs() / 1000);
  const int64_t period_ns = rover::SToNs(1.0 / rate_hz);
  const int64_t start = clock.MonotonicNs();
  int64_t next = start;
  rover::msg::BodyTwistCommand cmd;
  cmd.vehicle_id(vehicle_id);
  cmd.operator_id("test_commander");
  ROVER_LOG_INFO("commanding vx={} wz={} enable={} at {} Hz", vx, wz, enable, rate_hz);
  while (!g_stop.load()) {
    if (duration_s > 0 && rover::NsToS(clock.MonotonicNs() - start) > duration_s) break;
    cmd.seq(++seq);
    cmd.stamp_ns(clock.WallNs());
    cmd.twist().linear_mps().x(vx);
    cmd.twist().angular_radps().z(wz);
    cmd.enable(enable);
    writer->Write(cmd);
    next += period_ns;
    rover::SleepUntilMonotonicNs(next);
  }
  return 0;
}

// Loss accounting (the seq of a counting type read from raw CDR, gaps per instance,
// the file's loss record) and the snapshot triggers, on samples serialized by the
// contract's own generated types.
#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <vector>

#include "ros2_msgs.h"
#include "rover/record/loss.hpp"
#include "rover/record/snapshot_triggers.hpp"
#include "rover_msgs.h"

namespace rover::record {
namespace {

template <class T>
std::vector<std::byte> Cdr(const T& value) {
  std::vector<char> buffer(64 * 1024);
  eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  value.serialize(cdr);
  const auto* begin = reinterpret_cast<const std::byte*>(buffer.data());
  return std::vector<std::byte>(begin, begin + cdr.getSerializedDataLength());
}

TEST(CountingSeq, ReadsTheSeqOfEveryCountingTypeWhateverTheKeyLength) {
  for (const char* id : {"", "r", "rover-7", "a-vehicle-id-longer-than-eight"}) {
    rover::msg::VehicleState state;
    state.vehicle_id(id);
    state.stamp_ns(-5);
    state.seq(0x0102030405060708ULL);
    const auto bytes = Cdr(state);
    EXPECT_EQ(CountingSeq("rover::msg::VehicleState", bytes.data(), bytes.size()), 0x0102030405060708ULL)
        << id;
  }
  rover::msg::WheelCommand wheel;
  wheel.vehicle_id("rover1");
  wheel.seq(42);
  auto bytes = Cdr(wheel);
  EXPECT_EQ(CountingSeq("rover::msg::WheelCommand", bytes.data(), bytes.size()), 42u);
  rover::msg::SensorFrame frame;
  frame.seq(7);
  bytes = Cdr(frame);
  EXPECT_EQ(CountingSeq("rover::msg::SensorFrame", bytes.data(), bytes.size()), 7u);
  rover::msg::Diagnostics diagnostics;
  diagnostics.seq(9);
  bytes = Cdr(diagnostics);
  EXPECT_EQ(CountingSeq("rover::msg::Diagnostics", bytes.data(), bytes.size()), 9u);
  // The e-stop's seq is shared with the operator's commands: it does not count +1.
  rover::msg::EmergencyStop estop;
  bytes = Cdr(estop);
  EXPECT_FALSE(CountingSeq("rover::msg::EmergencyStop", bytes.data(), bytes.size()).has_value());
  // Too short, or not CDR.
  EXPECT_FALSE(CountingSeq("rover::msg::VehicleState", bytes.data(), 6).has_value());
  std::vector<std::byte> junk(64, std::byte{0xff});
  EXPECT_FALSE(CountingSeq("rover::msg::VehicleState", junk.data(), junk.size()).has_value());
}

TEST(SeqGaps, CountsWhatIsMissingPerInstanceAndRestartsOnAGoBack) {
  SeqGaps gaps;
  const std::array<std::uint8_t, 16> a{1};
  const std::array<std::uint8_t, 16> b{2};
  for (std::uint64_t seq : {1, 2, 3, 6, 7, 10}) gaps.Observe(0, a, seq);  // 4, 5, 8, 9 missing
  for (std::uint64_t seq : {100, 101, 102}) gaps.Observe(0, b, seq);      // another instance: none
  EXPECT_EQ(gaps.Gaps(0), 4u);
  EXPECT_EQ(gaps.Observe(0, a, 1), 0u);  // the writer restarted
  EXPECT_EQ(gaps.Observe(0, a, 3), 1u);
  EXPECT_EQ(gaps.Gaps(0), 5u);
  EXPECT_EQ(gaps.Gaps(3), 0u);
}

TEST(LossMetadata, RoundTripsPerTopic) {
  const mcap::Metadata m = LossMetadata({{"rt/rover/state", {1, 2, 3, 4}}, {"rt/rover/estop", {}}});
  EXPECT_EQ(m.name, kLossMetadataName);
  EXPECT_EQ(m.metadata.at("rt/rover/state"), "dds_lost=1 queue_dropped=2 snapshot_dropped=3 seq_gaps=4");
  const auto parsed = ParseLossMetadata(m);
  ASSERT_EQ(parsed.size(), 2u);
  EXPECT_EQ(parsed.at("rt/rover/state").Total(), 10u);
  EXPECT_EQ(parsed.at("rt/rover/estop").Total(), 0u);
}

TEST(AutoTriggers, ParsesListsAndNamesTheUnknownWord) {
  const auto all = ParseAutoTriggers("diagnostics,estop,stop");
  ASSERT_TRUE(all.ok());
  EXPECT_TRUE(all->estop && all->stop && all->diagnostics);
  const auto none = ParseAutoTriggers("none");
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->estop || none->stop || none->diagnostics);
  const auto bad = ParseAutoTriggers("estop,tipover");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("'tipover'"), std::string::npos);
}

constexpr std::uint64_t kStart = 1'000'000'000;

std::optional<SnapshotTrigger> CheckState(TriggerDetector& d, rover::msg::VehicleMode mode,
                                          const char* detail) {
  rover::msg::VehicleState state;
  state.vehicle_id("rover1");
  state.mode(mode);
  state.mode_detail(detail);
  const auto bytes = Cdr(state);
  return d.Check("rt/rover/state", kStart + 5, kStart + 5, bytes.data(), bytes.size());
}

TEST(TriggerDetector, AVehicleLeavingDrivingForATimeoutOrAFaultFiresButTheOperatorsStopDoesNot) {
  TriggerDetector d(AutoTriggers{}, kStart);
  EXPECT_FALSE(CheckState(d, rover::msg::MODE_STOPPED_NO_COMMAND, "no command yet"));  // first seen
  EXPECT_FALSE(CheckState(d, rover::msg::MODE_DRIVING, ""));
  const auto timeout =
      CheckState(d, rover::msg::MODE_STOPPED_NO_COMMAND, "no valid command within cmd_timeout");
  ASSERT_TRUE(timeout);
  EXPECT_EQ(timeout->kind, TriggerKind::kStop);
  EXPECT_EQ(timeout->time_ns, kStart + 5);
  EXPECT_NE(timeout->reason.find("command timeout"), std::string::npos);
  EXPECT_FALSE(CheckState(d, rover::msg::MODE_STOPPED_NO_COMMAND, ""));  // still stopped: no new event
  EXPECT_FALSE(CheckState(d, rover::msg::MODE_DEGRADED, ""));
  EXPECT_FALSE(CheckState(d, rover::msg::MODE_STOPPED, "operator sent enable = false"));
  EXPECT_FALSE(CheckState(d, rover::msg::MODE_DRIVING, ""));
  const auto fault = CheckState(d, rover::msg::MODE_STOPPED, "drivers: sensor frames stale");
  ASSERT_TRUE(fault);
  EXPECT_NE(fault->reason.find("sensor frames stale"), std::string::npos);
  EXPECT_FALSE(CheckState(d, rover::msg::MODE_ESTOP, ""));  // from STOPPED, not from DRIVING
}

TEST(TriggerDetector, AnEstopFiresOnlyWhenEngagedAndPublishedAfterTheStart) {
  TriggerDetector d(AutoTriggers{}, kStart);
  rover::msg::EmergencyStop estop;
  estop.vehicle_id("rover1");
  estop.operator_id("op1");
  estop.engaged(true);
  estop.reason("button");
  auto bytes = Cdr(estop);
  EXPECT_FALSE(
      d.Check("rt/rover/estop", kStart + 10, kStart - 1, bytes.data(), bytes.size()));  // latched, old
  const auto fired = d.Check("rt/rover/estop", kStart + 10, kStart + 9, bytes.data(), bytes.size());
  ASSERT_TRUE(fired);
  EXPECT_EQ(fired->kind, TriggerKind::kEstop);
  EXPECT_EQ(fired->reason, "e-stop of rover1 by op1: button");
  estop.engaged(false);
  bytes = Cdr(estop);
  EXPECT_FALSE(d.Check("rt/rover/estop", kStart + 20, kStart + 19, bytes.data(), bytes.size()));
  // Off: never fires, and the topic is not watched.
  TriggerDetector off(AutoTriggers{false, true, true}, kStart);
  EXPECT_FALSE(off.Watches("rt/rover/estop"));
  EXPECT_TRUE(off.Watches("rt/rover/bridge/snapshot"));
}

TEST(TriggerDetector, ADiagnosticTurningErrorFiresOncePerChange) {
  TriggerDetector d(AutoTriggers{}, kStart);
  const auto check = [&](std::uint8_t level) {
    diagnostic_msgs::msg::dds_::DiagnosticArray_ array;
    diagnostic_msgs::msg::dds_::DiagnosticStatus_ status;
    status.name("rover-vehicle: plant");
    status.message("sensor frames stale");
    status.level(level);
    array.status().push_back(status);
    const auto bytes = Cdr(array);
    return d.Check("rt/diagnostics", kStart + 1, kStart + 1, bytes.data(), bytes.size());
  };
  EXPECT_FALSE(check(2));  // in error when first seen: the state found, not an event
  EXPECT_FALSE(check(0));
  const auto fired = check(2);
  ASSERT_TRUE(fired);
  EXPECT_EQ(fired->kind, TriggerKind::kDiagnostics);
  EXPECT_EQ(fired->reason, "diagnostics error: rover-vehicle: plant: sensor frames stale");
  EXPECT_FALSE(check(2));
}

TEST(TriggerDetector, ARequestFiresWithWhoAskedAndWhy) {
  TriggerDetector d(AutoTriggers{false, false, false}, kStart);
  rover::msg::SnapshotRequest request;
  request.requester_id("op1@station");
  request.reason("odd noise");
  const auto bytes = Cdr(request);
  const auto fired = d.Check("rt/rover/bridge/snapshot", kStart + 3, kStart + 2, bytes.data(), bytes.size());
  ASSERT_TRUE(fired);
  EXPECT_EQ(fired->kind, TriggerKind::kRequest);
  EXPECT_EQ(fired->reason, "requested by op1@station: odd noise");
  // Bytes that do not decode fire nothing.
  EXPECT_FALSE(d.Check("rt/rover/bridge/snapshot", kStart + 3, kStart + 2, bytes.data(), 5));
}

}  // namespace
}  // namespace rover::record

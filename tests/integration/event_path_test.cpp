// The event-driven command path on the real process: rover-vehicle with the DDS plant,
// this test as its drivers (200 Hz sensor frames in, rt/rover/wheel_cmd read back) and a
// 1 kHz burst of rt/rover/cmd samples whose target jumps every 50 ms. Setpoints arrive
// between the loop's cycles, and no two successive setpoints differ by more than the
// twist limits allow over the time between them (vx and wz on flat ground at rest
// angles: a wheel rate changes by at most (dvx + d dwz) / R).
#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <mutex>
#include <random>
#include <thread>

#include "fake_drivers.hpp"
#include "rover/common/clock.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"
#include "stack_test.hpp"

namespace rover::testing {
namespace {

using namespace std::chrono_literals;

TEST(EventPath, OneKilohertzBurstIsRateLimitedOverRealTime) {
  const int domain = FreshDomainId();
  dds::ParticipantOptions options;
  options.domain_id = domain;
  options.name = "event_path_test";
  auto participant_created = dds::Participant::Create(options);
  ASSERT_TRUE(participant_created.ok()) << participant_created.status().message();
  auto participant = std::move(participant_created).value();

  struct Setpoint {
    int64_t stamp_ns;
    std::array<double, 6> rates;
    bool enable;
  };
  std::mutex m;
  std::vector<Setpoint> setpoints;
  FakeDrivers drivers(*participant, [&](const msg::WheelCommand& w, int64_t) {
    std::lock_guard<std::mutex> lock(m);
    setpoints.push_back({w.stamp_ns(), w.wheel_rate_radps(), w.enable()});
  });
  ASSERT_TRUE(drivers.ok()) << drivers.error();
  auto commands_created =
      dds::Writer<msg::BodyTwistCommandPubSubType>::Create(*participant, topics::kRoverCmd);
  ASSERT_TRUE(commands_created.ok()) << commands_created.status().message();
  auto commands = std::move(commands_created).value();
  auto vehicle =
      Process::Start(VehicleArgv(ROVER_VEHICLE_BIN, domain, {"--plant", "dds", "--log-level", "warn"}));
  ASSERT_TRUE(vehicle);
  const auto& clock = SystemClock::Instance();
  ASSERT_TRUE(commands->WaitForReaders(1, 20s)) << vehicle->LogTail();
  ASSERT_TRUE(WaitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(m);
        return setpoints.size() > 50;
      },
      20s))
      << vehicle->LogTail();

  msg::BodyTwistCommand c;
  c.vehicle_id("rover1");
  c.operator_id("event_path_test");
  c.enable(true);
  uint64_t seq = static_cast<uint64_t>(clock.WallNs() / 1000);
  std::mt19937 rng(1717);
  std::uniform_real_distribution<double> vx(-0.8, 0.8), wz(-0.8, 0.8);
  std::size_t first = 0;
  {
    std::lock_guard<std::mutex> lock(m);
    first = setpoints.size();
  }
  int64_t next = clock.MonotonicNs();
  for (int ms = 0; ms < 3000; ++ms) {
    if (ms % 50 == 0) {
      c.twist().linear_mps().x(vx(rng));
      c.twist().angular_radps().z(wz(rng));
    }
    c.seq(++seq);
    c.stamp_ns(clock.WallNs());
    commands->Write(c);
    next += SToNs(0.001);
    SleepUntilMonotonicNs(next);
  }
  vehicle->Signal(SIGINT);
  ASSERT_TRUE(vehicle->Wait(10s).has_value());

  std::lock_guard<std::mutex> lock(m);
  ASSERT_GT(setpoints.size(), first + 300);
  // Default limits: vx 0.8 accel / 1.5 decel, wz 2 / 4; R 0.24 m, d 0.30 m.
  const double max_wheel_accel = (1.5 + 0.30 * 4.0) / 0.24;  // [rad/s^2], the larger (decel)
  std::size_t between_cycles = 0, checked = 0;
  for (std::size_t i = first + 1; i < setpoints.size(); ++i) {
    const auto& a = setpoints[i - 1];
    const auto& b = setpoints[i];
    if (!a.enable || !b.enable) continue;
    // Stamps are taken at the write, after the limits' own clock reading (microseconds
    // apart, more if the process is preempted in between on a loaded machine): 5 ms of
    // slack per pair. A path that stepped the limits by a whole period (10 ms) per 1 ms
    // event would still exceed it.
    const double dt = NsToS(b.stamp_ns - a.stamp_ns) + 5e-3;
    for (std::size_t w = 0; w < 6; ++w) {
      ASSERT_LE(std::abs(b.rates[w] - a.rates[w]), max_wheel_accel * dt + 1e-9)
          << "setpoints " << i - 1 << " -> " << i << " wheel " << w << ", dt " << dt << " s";
    }
    ++checked;
    if (NsToS(b.stamp_ns - a.stamp_ns) < 0.009) ++between_cycles;
  }
  // The burst reached the drivers between cycles: far more setpoints than the loop's 300.
  EXPECT_GT(checked, 600u);
  EXPECT_GT(between_cycles, 300u);
}

}  // namespace
}  // namespace rover::testing

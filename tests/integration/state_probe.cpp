// Prints the vehicle's rt/rover/state as one line per sample, for multi-process
// tests that cannot subscribe in the test process (e.g. inside a network
// namespace): "state <stamp_ns> <mode> <max|wheel cmd|> <x_m> <z_m> <seq>".
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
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
  CLI::App app{"State probe: prints rt/rover/state samples", "state_probe"};
  std::string vehicle_id = "rover1";
  double duration_s = 0.0;
  int every = 1;
  rover::dds::DdsCliOptions dds;
  app.add_option("--vehicle-id", vehicle_id);
  app.add_option("--duration", duration_s, "[s], 0 = until killed");
  app.add_option("--every", every, "print every Nth sample")->check(CLI::PositiveNumber);
  rover::dds::AddDdsOptions(app, &dds);
  if (const int code = rover::dds::ParseCommandLine(app, argc, argv); code >= 0) return code;
  rover::log::Init("state_probe");
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  auto participant_created =
      rover::dds::Participant::Create(rover::dds::ToParticipantOptions(dds, "state_probe"));
  if (!participant_created.ok()) {
    ROVER_LOG_ERROR("{}", participant_created.status().message());
    return 1;
  }
  auto participant = std::move(participant_created).value();
  std::atomic<long> n{0};
  auto reader_created = rover::dds::Reader<rover::msg::VehicleStatePubSubType>::Create(
      *participant, rover::topics::kState,
      [&](const rover::msg::VehicleState& s, const rover::dds::SampleMeta&) {
        if (s.vehicle_id() != vehicle_id) return;
        if (n.fetch_add(1) % every != 0) return;
        double max_wheel = 0.0;
        for (double w : s.wheel_rate_command_radps()) max_wheel = std::max(max_wheel, std::abs(w));
        std::printf("state %lld %d %.4f %.4f %.4f %llu\n", static_cast<long long>(s.stamp_ns()),
                    static_cast<int>(s.mode()), max_wheel, s.position_w_m().x(), s.position_w_m().z(),
                    static_cast<unsigned long long>(s.seq()));
        std::fflush(stdout);
      });
  if (!reader_created.ok()) {
    ROVER_LOG_ERROR("{}", reader_created.status().message());
    return 1;
  }
  auto reader = std::move(reader_created).value();
  const auto& clock = rover::SystemClock::Instance();
  const int64_t start = clock.MonotonicNs();
  while (!g_stop.load() && (duration_s <= 0 || rover::NsToS(clock.MonotonicNs() - start) < duration_s)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

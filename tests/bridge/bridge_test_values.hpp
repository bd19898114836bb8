#pragma once
// The field values bridge_test_publisher puts into VehicleState sample `seq`, so the
// tests can check a recording (or a replay) field by field without a side channel.
#include <cstdint>
#include <string>

#include "rover_msgs.h"

namespace rover::bridge_test {

inline constexpr const char* kVehicleId = "rover-bridge-test";
inline constexpr const char* kUnknownType = "bridge_test::UnknownThing";
inline constexpr const char* kUnknownTopic = "rt/bridge_test/unknown";

inline double WheelRate(std::uint64_t seq, std::size_t k) {
  return 0.5 * static_cast<double>(k) + 0.001 * static_cast<double>(seq);
}
inline double LinearX(std::uint64_t seq) { return 0.01 * static_cast<double>(seq); }
inline double Sigma(std::uint64_t seq) { return 100.0 + static_cast<double>(seq); }
inline std::string ModeDetail(std::uint64_t seq) { return "test sample " + std::to_string(seq); }

/// Sample `seq` with the given stamp [ns since epoch].
inline rover::msg::VehicleState StateSample(std::uint64_t seq, std::int64_t stamp_ns) {
  rover::msg::VehicleState s;
  s.vehicle_id(kVehicleId);
  s.stamp_ns(stamp_ns);
  s.seq(seq);
  s.mode(rover::msg::VehicleMode::MODE_DRIVING);
  s.mode_detail(ModeDetail(seq));
  for (std::size_t k = 0; k < 6; ++k) {
    s.wheel_rate_command_radps()[k] = WheelRate(seq, k);
    s.wheel_rate_measured_radps()[k] = -WheelRate(seq, k);
  }
  s.commanded_twist().linear_mps().x(LinearX(seq));
  s.sigma(Sigma(seq));
  s.command_source("rover/cmd");
  s.last_command_seq(seq);
  return s;
}

}  // namespace rover::bridge_test

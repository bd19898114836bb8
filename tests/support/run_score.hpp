#pragma once
// A closed-loop run scored from its recording, as anyone can score one: every recorded
// rt/rover/state joined to its rt/rover/sim/truth on the frame it names
// (VehicleState.sensor_seq == SimTruth.seq), then over the driving states (DRIVING or
// DEGRADED: the mission, as the in-process targets score it) the gamma error per pod
// (sim::GammaErrorAccumulator, the vehicle's own rules) and the share whose wheel
// commands are within 0.05 rad/s or 5 % of the no-slip rates; the gamma error of the
// states after the drive apart (the stop and the standing rover); the distance covered
// on the course and the vehicle's pose (its odometry) against the true pose. The one
// scorer of the live-stack tests and benchmarks.
#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "rover/mcap/reader.hpp"
#include "rover/sim/gamma_error.hpp"

namespace rover::msg {
class VehicleState;
}  // namespace rover::msg

namespace rover::testing {

/// The states a run is scored on: the mission (DRIVING or DEGRADED).
bool IsDriving(const msg::VehicleState& s);

/// One recorded message decoded as its IDL type (`PubSubT` from rover_msgsPubSubTypes.h);
/// false for bytes that are not one (the generated code throws on some, e.g. a file
/// recorded with an older version of the type).
template <class PubSubT>
bool DecodeCdr(const mcap::MessageView& m, typename PubSubT::type* out) {
  PubSubT support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(m.message.data_size));
  std::memcpy(payload.data, m.message.data, m.message.data_size);
  payload.length = static_cast<uint32_t>(m.message.data_size);
  try {
    return support.deserialize(&payload, out);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

struct RunScore {
  std::size_t states = 0;                            ///< recorded states (one per frame they name)
  std::size_t truths = 0;                            ///< recorded truths
  std::size_t joined = 0;                            ///< states with their truth
  std::size_t undecodable = 0;                       ///< messages that did not decode
  std::vector<uint64_t> states_without_truth;        ///< sensor_seq of each (after the first truth)
  uint64_t first_truth_seq = 0, last_truth_seq = 0;  ///< the truths' seq range
  uint64_t last_state_seq = 0;                       ///< the newest frame a state named
  sim::GammaErrorSummary gamma;                      ///< pods [front, central, rear], driving
  sim::GammaErrorSummary gamma_after_drive;          ///< the same, states after the drive
  std::size_t driving = 0;                           ///< joined states in DRIVING or DEGRADED
  std::size_t no_slip = 0;  ///< of those, every wheel within 0.05 rad/s or 5 % of no-slip
  double course_x_start_m = 0.0;
  double course_x_end_m = 0.0;
  double path_m = 0.0;                ///< the true path length of O
  double position_error_m = 0.0;      ///< |odometry displacement - true displacement| at the end
  double max_position_error_m = 0.0;  ///< the largest along the run
  double heading_error_deg = 0.0;     ///< odometry heading - true heading at the end
  double max_pitch_error_deg = 0.0;   ///< |odometry pitch - true pitch|, the largest
  std::array<double, 3> odometry_displacement_m{};  ///< at the end, in the odometry frame
  std::array<double, 3> true_displacement_m{};      ///< at the end, in the simulator's W
  std::size_t nan_wheel_commands = 0;               ///< states with a non-finite wheel command
  /// The true tip-over stability (assist::RoverForceAngle of the true configuration, the
  /// default geometry, over its value at the first truth: 1 as at the start, 0 tipping),
  /// the least over the joined states, and the course x there.
  double min_true_stability = 1.0;
  double min_true_stability_course_x_m = 0.0;
  /// The last driving state (DRIVING or DEGRADED): its mode, its mode's detail, and its
  /// largest wheel command [rad/s].
  int last_driving_mode = -1;
  std::string last_driving_detail;
  double last_driving_wheel_command_radps = 0.0;

  [[nodiscard]] double no_slip_share() const {
    return driving == 0 ? 0.0 : static_cast<double>(no_slip) / static_cast<double>(driving);
  }
  [[nodiscard]] double travelled_m() const { return course_x_end_m - course_x_start_m; }
  [[nodiscard]] double worst_gamma_rms_deg() const;
  /// One line: per pod gamma RMS and worst, no-slip share, travelled, pose errors.
  [[nodiscard]] std::string Describe() const;
};

/// Scores the recording at `mcap_path` (states and truths of `vehicle_id`). A file that
/// cannot be read scores nothing (states == 0).
RunScore ScoreRecording(const std::string& mcap_path, const std::string& vehicle_id = "rover1");

/// The vehicle's margin prediction (rt/rover/prediction) against the truth of the same
/// recording: each riser contact of the central and rear pods (a jump of that pod's true
/// contact angle toward a face by more than 20 deg, stamped by its frame) against the
/// predictions made before it that name a riser ahead of that pod. Times are when the
/// recorder received each message (the truth of a frame a few ms after its sample, a
/// prediction as it was published), the one clock of both plants; the rate is from the
/// predictions' own stamps.
struct PredictionScore {
  struct Contact {
    int pod = 0;                     ///< 0 central, 2 rear
    double time_s = 0.0;             ///< since the first truth was received
    double lead_s = -1.0;            ///< contact minus the first prediction naming it (< 0: none)
    double margin_ahead = 0.0;       ///< climb margin by the newest prediction >= 1 s before contact
    double margin_at_contact = 0.0;  ///< ... and by the newest prediction before contact
    double height_m = 0.0;           ///< riser height by the newest prediction before contact
    [[nodiscard]] double MarginError() const;  ///< |ahead - at contact| / at contact
  };
  std::size_t predictions = 0;  ///< of the vehicle, decoded
  std::size_t valid = 0;
  std::size_t undecodable = 0;
  double valid_rate_hz = 0.0;  ///< valid predictions over their stamps' span
  std::vector<Contact> contacts;
  [[nodiscard]] std::string Describe() const;
};
PredictionScore ScorePredictions(const std::string& mcap_path, const std::string& vehicle_id = "rover1");

/// The plant interface as a recording holds it (rt/rover/wheel_cmd, rt/rover/sensors,
/// rt/rover/diagnostics), by receive time: what the drivers were sent and sent.
struct PlantStream {
  struct Setpoint {
    int64_t log_time_ns = 0;
    bool enable = false;
    std::array<double, 6> wheel_rate_radps{};
    [[nodiscard]] bool zero() const;
    [[nodiscard]] bool finite() const;
  };
  struct Frame {
    int64_t log_time_ns = 0;
    uint64_t seq = 0;
    std::string vehicle_id;
    bool finite = true;  ///< every IMU reading finite
  };
  std::vector<Setpoint> setpoints;
  std::vector<Frame> frames;
  /// The vehicle's last rt/rover/diagnostics values (plant_frames_* ...), by key.
  std::vector<std::pair<std::string, std::string>> last_diagnostics;
  [[nodiscard]] uint64_t Counter(const std::string& key) const;  ///< 0 when absent
};
PlantStream ReadPlantStream(const std::string& mcap_path);

}  // namespace rover::testing

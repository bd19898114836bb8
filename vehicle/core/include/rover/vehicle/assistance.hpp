#pragma once
// Operator assistance in the vehicle (docs/ASSIST.md): the terrain memory fed from
// every published state's estimate, the margin predictor on it at
// `assist.prediction_rate_hz`, and the warning line, all on the state thread, off the
// control loop. Only the estimate goes in: the memory never sees a simulator's truth.
#include <cstdint>
#include <limits>

#include "rover/assist/predictor.hpp"
#include "rover/assist/speed_assist.hpp"
#include "rover/assist/terrain_memory.hpp"
#include "rover/assist/warnings.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"

namespace rover::vehicle {

/// The memory's sample for one cycle: its estimate, its body gyro, dt since the last.
[[nodiscard]] assist::EstimateSample EstimateSampleOf(const CycleOutput& out, double dt_s);

class Assistance {
 public:
  explicit Assistance(const VehicleConfig& config);

  /// One state's cycle output. True when a prediction is due (every
  /// 1 / prediction_rate_hz of the plant's sensor time; never with the rate 0).
  bool Observe(const CycleOutput& out);
  /// The prediction for the cycle's limited command from the odometry pose, its warning
  /// line (Warning::new_event: log it) and, with assist.speed_assist, the speed limit.
  const assist::Prediction& Predict(const CycleOutput& out, const assist::Pose2& pose);

  [[nodiscard]] const assist::TerrainMemory& memory() const { return memory_; }
  [[nodiscard]] const assist::Predictor& predictor() const { return predictor_; }
  [[nodiscard]] const assist::Prediction& prediction() const { return predictor_.prediction(); }
  [[nodiscard]] const assist::Warning& warning() const { return warnings_.warning(); }
  /// The forward speed limit of the last prediction (none without assist.speed_assist).
  [[nodiscard]] const assist::SpeedLimit& speed_limit() const { return speed_limit_; }

 private:
  const VehicleConfig& config_;
  assist::TerrainMemory memory_;
  assist::Predictor predictor_;
  assist::WarningTracker warnings_;
  assist::SpeedAssist speed_;
  assist::SpeedLimit speed_limit_{std::numeric_limits<double>::infinity(), ""};
  double last_stamp_s_ = -1.0;
  double next_prediction_s_ = 0.0;
};

}  // namespace rover::vehicle

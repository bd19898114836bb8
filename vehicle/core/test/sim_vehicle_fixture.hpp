#pragma once
// The fixture the vehicle_core tests share: the vehicle's cycle over the simulator
// plant on a course, with an injected clock, and the loop's rates and the command
// timeouts written out (the tests' expectations depend on them, not on the defaults).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "rover/vehicle/estimator_source.hpp"
#include "rover/sim/sim_plant.hpp"
#include "rover/sim/terrain.hpp"
#include "rover/sim_plant/truth_source.hpp"
#include "rover/vehicle/config.hpp"
#include "rover/vehicle/cycle.hpp"

namespace rover::vehicle {

constexpr double kLoopRateHz = 100.0;
constexpr double kSensorRateHz = 200.0;
constexpr double kDt = 1.0 / kLoopRateHz;
constexpr double kCmdTimeoutS = 0.25;  ///< = 25 cycles at kLoopRateHz
constexpr double kMaxStampAgeS = 0.5;

/// The defaults of config/vehicle.toml for what the tests depend on, set explicitly.
inline VehicleConfig TestVehicleConfig() {
  VehicleConfig config;
  config.loop_rate_hz = kLoopRateHz;
  config.sim.rate_hz = kSensorRateHz;
  config.control.cmd_timeout_s = kCmdTimeoutS;
  config.control.cmd_vel_timeout_s = kCmdTimeoutS;
  config.control.max_stamp_age_s = kMaxStampAgeS;
  config.control.max_stamp_future_s = kMaxStampAgeS;
  return config;
}

inline sim::SimOptions TestSimOptions(const VehicleConfig& config, const std::string& course, uint32_t seed) {
  sim::SimOptions sim;
  sim::UseCalibratedSensors(&sim);
  sim.geometry = config.geometry;
  sim.course = sim::BuiltinCourse(course).value();
  sim.seed = seed;
  return sim;
}

inline control::BodyTwistCommand TestCommand(const VehicleConfig& config, const Clock& clock, uint64_t seq,
                                             double vx, double wz = 0.0, const char* operator_id = "test") {
  control::BodyTwistCommand c;
  c.vehicle_id = config.vehicle_id;
  c.operator_id = operator_id;
  c.seq = seq;
  c.stamp_ns = clock.WallNs();
  c.twist[model::kVx] = vx;
  c.twist[model::kWz] = wz;
  c.enable = true;
  return c;
}

inline control::EmergencyStop TestEstop(const VehicleConfig& config, const Clock& clock, uint64_t seq,
                                        bool engaged) {
  control::EmergencyStop e;
  e.vehicle_id = config.vehicle_id;
  e.operator_id = "test";
  e.seq = seq;
  e.stamp_ns = clock.WallNs();
  e.engaged = engaged;
  return e;
}

class SimVehicleTest : public ::testing::Test {
 protected:
  /// The plant on `course` and a cycle on the simulator's truth (`truth`) or on the
  /// estimator, primed with one plant step at rest.
  void Make(bool truth, const std::string& course = "flat", uint32_t seed = 3) {
    plant_ = std::make_unique<sim::SimPlant>(TestSimOptions(config_, course, seed), config_.loop_rate_hz,
                                             config_.sim.rate_hz);
    std::unique_ptr<ConfigurationSource> source;
    if (truth) {
      source = std::make_unique<sim_plant::TruthConfigurationSource>(plant_->Truth());
    } else {
      source = MakeEstimatorSource(config_);
    }
    cycle_ = std::make_unique<VehicleCycle>(config_, clock_, std::move(source));
    ASSERT_TRUE(plant_->Apply(model::WheelRates::Zero(), false, kDt).ok());
    Observe();
  }
  /// The plant's new frames into the estimator, and the estimate shared with the event
  /// path, as the loop does after the plant ran.
  const CycleOutput& Observe() {
    frames_.clear();
    plant_->TakeSensorFrames(&frames_);
    cycle_->Observe(frames_);
    cycle_->ShareEstimate();
    return cycle_->output();
  }
  control::BodyTwistCommand Cmd(double vx, double wz = 0.0) {
    return TestCommand(config_, clock_, ++seq_, vx, wz);
  }
  /// One loop cycle: the clock a period on, compute, the plant, observe.
  const CycleOutput& Tick() {
    clock_.AdvanceS(kDt);
    const auto& out = cycle_->Compute(kDt, hw::Health::Ok());
    EXPECT_TRUE(plant_->Apply(out.wheel_command_radps, out.wheels_enabled, kDt).ok());
    return Observe();
  }

  VehicleConfig config_ = TestVehicleConfig();
  ManualClock clock_;
  std::unique_ptr<sim::SimPlant> plant_;
  std::unique_ptr<VehicleCycle> cycle_;
  std::vector<hw::SensorFrame> frames_;
  uint64_t seq_ = 0;
};

}  // namespace rover::vehicle

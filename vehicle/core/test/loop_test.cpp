// The vehicle's fixed-rate loop (ControlLoop::Run, as rover-vehicle runs it) with an
// injected fault: whatever ends the loop (an exception from the plant, a stop request
// as the signal handler makes it, the configured duration), the last wheel command
// the plant saw is zero wheels, disabled.
#include "rover/vehicle/loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>

#include "sim_vehicle_fixture.hpp"

namespace rover::vehicle {
namespace {

// The simulator plant with a fault hook: it records every command it is given and
// calls `fault` with the cycle number (1-based) from Apply and TakeSensorFrames.
class FaultyPlant final : public hw::Plant {
 public:
  enum class Site { kApply, kTakeSensorFrames };
  explicit FaultyPlant(const VehicleConfig& config)
      : sim_(TestSimOptions(config, "flat", 7), config.loop_rate_hz, config.sim.rate_hz) {}
  Status Apply(const model::WheelRates& rates, bool enable, double dt_s) override {
    ++applies;
    if (fault) fault(Site::kApply, applies);
    last_rates = rates;
    last_enable = enable;
    if (enable) largest_norm = std::max(largest_norm, rates.norm());
    if (enable) enabled_after_refusal += refuse_from > 0 && applies > refuse_from ? 1 : 0;
    const Status stepped = sim_.Apply(rates, enable, dt_s);
    if (refuse_from > 0 && applies >= refuse_from) {
      return Status(StatusCode::kUnavailable, "injected: wheel drivers refuse setpoints");
    }
    return stepped;
  }
  void TakeSensorFrames(std::vector<hw::SensorFrame>* frames) override {
    if (fault) fault(Site::kTakeSensorFrames, applies);
    sim_.TakeSensorFrames(frames);
  }
  [[nodiscard]] hw::Health CheckHealth() const override { return sim_.CheckHealth(); }
  [[nodiscard]] const char* Kind() const override { return "faulty-sim"; }
  [[nodiscard]] bool TakesSetpointsBetweenCycles() const override { return between_cycles; }
  [[nodiscard]] const sim::GroundTruth* Truth() const { return sim_.Truth(); }

  std::function<void(Site, int)> fault;
  int refuse_from = 0;            ///< Apply returns an error from this call on (0: never)
  int enabled_after_refusal = 0;  ///< enabled setpoints after the first refusal
  bool between_cycles = false;
  int applies = 0;
  model::WheelRates last_rates = model::WheelRates::Constant(-1.0);
  bool last_enable = true;
  double largest_norm = 0.0;

 private:
  sim::SimPlant sim_;
};

class RecordingSink final : public StateSink {
 public:
  void PostState(const CycleOutput& out) override {
    ++states;
    last_mode = out.control.mode;
    last_detail = out.control.detail;
  }
  void PostDiagnostics(const LoopDiagnostics& /*diagnostics*/) override { ++diagnostics; }
  int states = 0;
  int diagnostics = 0;
  control::Mode last_mode = control::Mode::kStarting;
  std::string last_detail;
};

class LoopTest : public ::testing::Test {
 protected:
  LoopTest() {
    // Written out: the loop's rate, and a command timeout long enough that the one
    // command below keeps the rover driving until the fault.
    config_.loop_rate_hz = kLoopRateHz;
    config_.state_rate_hz = 50.0;
    config_.diagnostics_rate_hz = 10.0;
    config_.control.cmd_timeout_s = 10.0;
    config_.control.max_stamp_age_s = 10.0;
    config_.duration_s = 0.0;
  }
  // Builds the vehicle around the plant and drives it at 0.3 m/s.
  void Start() {
    cycle_ = std::make_unique<VehicleCycle>(
        config_, clock_, std::make_unique<sim_plant::TruthConfigurationSource>(plant_.Truth()));
    commands_ = std::make_unique<CommandPath>(*cycle_, plant_, config_.event_driven);
    loop_ = std::make_unique<ControlLoop>(config_, clock_, *commands_, sink_);
    commands_->OnCommand(TestCommand(config_, clock_, 1, 0.3));
  }
  void ExpectWheelsCommandedToZero() {
    EXPECT_GT(plant_.largest_norm, 1.0) << "the rover never drove before the fault";
    EXPECT_TRUE(plant_.last_rates.isZero()) << plant_.last_rates.transpose();
    EXPECT_FALSE(plant_.last_enable);
  }

  VehicleConfig config_ = TestVehicleConfig();
  const Clock& clock_ = SystemClock::Instance();
  FaultyPlant plant_{config_};
  RecordingSink sink_;
  std::unique_ptr<VehicleCycle> cycle_;
  std::unique_ptr<CommandPath> commands_;
  std::unique_ptr<ControlLoop> loop_;
  std::atomic<bool> stop_{false};
};

TEST_F(LoopTest, AThrowFromTheSensorsLeavesTheWheelsCommandedToZero) {
  plant_.fault = [](FaultyPlant::Site site, int cycle) {
    if (site == FaultyPlant::Site::kTakeSensorFrames && cycle == 60) {
      throw std::runtime_error("injected: sensor driver failed");
    }
  };
  Start();
  EXPECT_THROW(loop_->Run(stop_), std::runtime_error);
  EXPECT_EQ(plant_.applies, 61);  // 60 cycles, then the guard's zero
  ExpectWheelsCommandedToZero();
}

TEST_F(LoopTest, AThrowFromTheWheelDriversLeavesTheWheelsCommandedToZero) {
  // The 60th setpoint write fails; the guard's zero after it reaches the drivers.
  plant_.fault = [](FaultyPlant::Site site, int apply) {
    if (site == FaultyPlant::Site::kApply && apply == 60) {
      throw std::runtime_error("injected: wheel driver write failed");
    }
  };
  Start();
  EXPECT_THROW(loop_->Run(stop_), std::runtime_error);
  EXPECT_EQ(plant_.applies, 61);
  ExpectWheelsCommandedToZero();
}

TEST_F(LoopTest, SetpointsTheDriversRefuseStopTheVehicleAsAnUnhealthyPlant) {
  // From the 60th setpoint on the drivers answer with an error (not a throw): every
  // cycle after it brakes, and the state says why.
  plant_.refuse_from = 60;
  config_.duration_s = 1.0;
  Start();
  loop_->Run(stop_);
  EXPECT_GT(plant_.applies, 70);
  EXPECT_EQ(plant_.enabled_after_refusal, 0);
  ExpectWheelsCommandedToZero();
  EXPECT_TRUE(commands_->last_apply_failed());
}

TEST_F(LoopTest, AStopRequestLeavesZeroWheelsAndPostsTheShutdownState) {
  // What SIGINT/SIGTERM do: the handler sets the flag the loop watches.
  plant_.fault = [this](FaultyPlant::Site site, int cycle) {
    if (site == FaultyPlant::Site::kTakeSensorFrames && cycle == 60) stop_.store(true);
  };
  Start();
  loop_->Run(stop_);
  // The request comes while the 61st cycle reads its frames (after 60 writes): that
  // cycle ends, then the loop stops.
  EXPECT_EQ(loop_->cycles(), 61u);
  ExpectWheelsCommandedToZero();
  EXPECT_EQ(sink_.last_mode, control::Mode::kStopped);
  EXPECT_EQ(sink_.last_detail, "vehicle shutting down");
  EXPECT_GT(sink_.diagnostics, 0);
}

TEST_F(LoopTest, TheConfiguredDurationEndsWithZeroWheels) {
  config_.duration_s = 0.6;
  Start();
  loop_->Run(stop_);
  EXPECT_GT(loop_->cycles(), 30u);
  ExpectWheelsCommandedToZero();
  EXPECT_EQ(sink_.last_detail, "vehicle shutting down");
}

TEST_F(LoopTest, NoEventSetpointReachesThePlantAfterTheShutdownZero) {
  plant_.between_cycles = true;  // as the DDS plant: the event path is on
  config_.event_driven = true;
  config_.duration_s = 0.3;
  Start();
  ASSERT_TRUE(commands_->event_path());
  loop_->Run(stop_);
  const int applies = plant_.applies;
  ExpectWheelsCommandedToZero();
  // A command accepted after the shutdown computes, but never reaches the plant.
  commands_->OnCommand(TestCommand(config_, clock_, 2, 0.3));
  EXPECT_EQ(plant_.applies, applies);
  EXPECT_TRUE(plant_.last_rates.isZero());
}

}  // namespace
}  // namespace rover::vehicle

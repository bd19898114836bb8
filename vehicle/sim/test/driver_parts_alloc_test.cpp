// The driver parts allocate nothing per step (rover-sim steps them at 200 Hz): the
// motors, and the faults with every fault on at once.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "rover/sim/drivetrain.hpp"
#include "rover/sim/frame_faults.hpp"

namespace rover::sim {
namespace {

TEST(DriverPartsAlloc, StepsAllocateNothing) {
  const long probe = testing::AllocationCount();
  testing::AllocateOnceForTheCounter();
  ASSERT_EQ(testing::AllocationCount() - probe, 1) << "the counter is not linked";

  Drivetrain motors{DrivetrainOptions{}};
  FrameFaultOptions o;
  o.jitter_s = 0.02;
  o.drop_fraction = 0.1;
  o.duplicate_fraction = 0.1;
  o.reorder_fraction = 0.1;
  o.stall_at_s = 1.0;
  o.stall_for_s = 0.2;
  o.stuck_encoder_wheel = 1;
  o.stuck_encoder_at_s = 0.5;
  o.invalid_imu = ImuChoice::kRear;
  o.invalid_imu_at_s = 0.5;
  o.invalid_imu_for_s = 0.5;
  o.imu_nan = true;
  o.clock_step_at_s = 1.5;
  o.clock_step_s = -1.0;
  FrameFaults faults(o);
  hw::SensorFrame frame, out;
  const model::WheelRates setpoint = model::WheelRates::Constant(2.0);

  const long before = testing::AllocationCount();
  for (int k = 1; k <= 600; ++k) {
    const double t_s = 0.005 * k;
    motors.Step(setpoint, k < 300, 0.005);
    frame.seq = static_cast<uint64_t>(k);
    frame.stamp_s = t_s;
    faults.Corrupt(&frame, t_s);
    faults.Push(frame, t_s);
    while (faults.Pop(t_s, &out)) {
    }
  }
  EXPECT_EQ(testing::AllocationCount() - before, 0);
  EXPECT_GT(faults.Stats().published, 0u);
}

}  // namespace
}  // namespace rover::sim

// Estimator::Update and the wheel-command shaping perform no heap allocation per cycle:
// this executable links the counting operator new/delete of tests/support
// (rover::alloc_counter) and brackets the calls.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "rover/control/wheel_shaper.hpp"
#include "rover/estimator/estimator.hpp"
#include "rover/sim/simulator.hpp"

using rover::testing::AllocationCount;

namespace rover::estimator {
namespace {

TEST(estimator_NoAllocation, CountingOperatorNewSeesTestAllocations) {
  const long before = AllocationCount();
  rover::testing::AllocateOnceForTheCounter();
  EXPECT_EQ(AllocationCount() - before, 1);
}

// Recorded stair frames (with motion acceleration, impacts, slip-free rates), then
// every update path: both tilt models, the inertial option (with the terrain trace
// recorded and used), a Reset.
TEST(estimator_NoAllocation, UpdateDoesNotAllocate) {
  sim::SimOptions so;
  sim::UseCalibratedSensors(&so);
  so.course = sim::BuiltinCourse("stairs").value();
  so.joint_encoders_enabled = false;
  sim::Simulator sim(so);
  std::vector<hw::SensorFrame> frames;
  frames.reserve(2000);
  for (int k = 0; k < 2000; ++k) {
    sim.Step(sim.NoSlipWheelRates(0.3), 0.005);
    frames.push_back(sim.LatestSensors());
  }
  EstimatorOptions a;
  EstimatorOptions b;
  b.tilt_motion_model = false;
  b.inertial_velocity = true;
  Estimator ea(a);
  Estimator eb(b);
  control::WheelShaper shaper;
  const long before = AllocationCount();
  double sum = 0.0;
  bool traced = false;
  for (const hw::SensorFrame& f : frames) {
    sum += ea.Update(f).front.gamma_rad + eb.Update(f).rear.alpha_rad;
    traced = traced || ea.Output().trace_anchored[2];
    sum += shaper.Step(control::WheelVector::Constant(1.0), false, 1.0, true, 0.005)(0);
  }
  ea.Reset();
  // (The first frames start from rest at full speed: an impact the tilt init skips.)
  for (std::size_t k = 0; k < 20; ++k) sum += ea.Update(frames[k]).front.alpha_rad;
  const long after = AllocationCount();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_TRUE(traced);
  EXPECT_TRUE(ea.Output().initialized);
}

}  // namespace
}  // namespace rover::estimator

// Estimator::Update and the wheel-command shaping perform no heap allocation per cycle:
// this executable replaces the global operator new/delete with counting versions and
// brackets the calls (the pattern of vehicle/model/test/alloc_test.cpp).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "rover/control/wheel_shaper.hpp"
#include "rover/estimator/estimator.hpp"
#include "rover/sim/simulator.hpp"

namespace {
std::atomic<long> g_allocations{0};
int* volatile g_sink = nullptr;  // volatile: the compiler may not elide new/delete
}  // namespace

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace rover::estimator {
namespace {

TEST(estimator_NoAllocation, CountingOperatorNewSeesTestAllocations) {
  const long before = g_allocations.load();
  g_sink = new int(3);
  delete g_sink;
  EXPECT_EQ(g_allocations.load() - before, 1);
}

// Recorded stair frames (with motion acceleration, impacts, slip-free rates), then
// every update path: both tilt models, the inertial option, a Reset.
TEST(estimator_NoAllocation, UpdateDoesNotAllocate) {
  sim::SimOptions so;
  so.course = *sim::BuiltinCourse("stairs").course;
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
  const long before = g_allocations.load();
  double sum = 0.0;
  for (const hw::SensorFrame& f : frames) {
    sum += ea.Update(f).front.gamma_rad + eb.Update(f).rear.alpha_rad;
    sum += shaper.Step(control::WheelVector::Constant(1.0), false, 1.0, true, 0.005)(0);
  }
  ea.Reset();
  // (The first frames start from rest at full speed: an impact the tilt init skips.)
  for (std::size_t k = 0; k < 20; ++k) sum += ea.Update(frames[k]).front.alpha_rad;
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_TRUE(ea.Output().initialized);
}

}  // namespace
}  // namespace rover::estimator

// The per-cycle calls perform no heap allocation: this executable links the counting
// operator new/delete of tests/support (rover::alloc_counter) and brackets the calls.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "rover/model/model.hpp"

using rover::testing::AllocationCount;

namespace rover::model {
namespace {

TEST(NoAllocation, CountingOperatorNewSeesTestAllocations) {
  const long before = AllocationCount();
  rover::testing::AllocateOnceForTheCounter();  // the counter works, so a zero below means something
  EXPECT_EQ(AllocationCount() - before, 1);
}

TEST(NoAllocation, InverseForwardAndTractionDoNotAllocate) {
  const Geometry g;
  Configuration c;
  c.front = {0.2, 0.1, -0.4};
  c.rear = {-0.15, -0.05, 0.3};
  c.gamma0_rad = 0.05;
  Configuration singular = c;
  singular.front.gamma_rad = -1.5707963267948966;
  const Twist V(Eigen::Vector3d(0.0, 0.1, 0.4), Eigen::Vector3d(2.0, 0.0, 0.05));

  const long before = AllocationCount();
  const InverseResult inv = InverseVelocity(g, c, V, 4.0);  // saturates
  const InverseResult inv_singular = InverseVelocity(g, singular, V, 4.0);
  const ForwardResult fwd = ForwardVelocity(g, c, inv.wheel_rates_radps);
  const TractionResult tr = Traction(g, c, 40.0);
  const ClimbCheck cc = StepClimb(g, 0.4, DefaultClimbLoads(g));
  const ReciprocalSystem rs = ComputeReciprocalSystemNumeric(g, c);
  const long after = AllocationCount();

  EXPECT_EQ(after - before, 0);
  // Use the results so nothing is optimised away, and check they are meaningful.
  EXPECT_TRUE(inv.saturated);
  EXPECT_TRUE(inv_singular.singular);
  EXPECT_LT(fwd.residual_norm, 1e-9);
  EXPECT_GT(tr.sigma, 0.0);
  EXPECT_TRUE(cc.climbable);
  EXPECT_GT(rs.b_diag.minCoeff(), 0.0);
}

}  // namespace
}  // namespace rover::model

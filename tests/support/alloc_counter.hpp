#pragma once
// Heap-allocation counting for "no allocation per cycle" tests. Linking
// rover::alloc_counter replaces the global operator new/delete of the whole test
// executable with counting versions (so such a test is an executable of its own);
// a test brackets the calls it checks:
//   const long before = rover::testing::AllocationCount();
//   ... the per-cycle calls ...
//   EXPECT_EQ(rover::testing::AllocationCount() - before, 0);

namespace rover::testing {

/// Every operator new (plain, array, nothrow, aligned) this process has made so far.
long AllocationCount();

/// Allocates and frees one int through operator new: a test that sees
/// AllocationCount() grow by one knows the counter is linked and counting, so a zero
/// elsewhere means something.
void AllocateOnceForTheCounter();

}  // namespace rover::testing

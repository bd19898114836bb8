// The snapshot memory: the window and the byte bound, drops counted per topic, the
// latched state at any time, no allocation once warm.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "alloc_counter.hpp"
#include "rover/record/snapshot_buffer.hpp"

namespace rover::record {
namespace {

constexpr std::uint64_t kMs = 1'000'000;

struct Msg {
  std::vector<std::byte> bytes;
  BufferedMessage view;
};

// A message of `size` bytes whose bytes all equal `fill`.
Msg Make(std::uint64_t topic, std::uint64_t t_ns, std::size_t size, std::uint8_t fill,
         std::uint8_t instance = 0) {
  Msg m;
  m.bytes.assign(size, std::byte{fill});
  m.view.topic_index = static_cast<std::uint32_t>(topic);
  m.view.log_time_ns = t_ns;
  m.view.publish_time_ns = t_ns;
  m.view.instance[0] = instance;
  m.view.data = m.bytes.data();
  m.view.size = size;
  return m;
}

std::vector<std::uint64_t> Times(const SnapshotBuffer& b, std::uint64_t from) {
  std::vector<std::uint64_t> out;
  b.ForEachFrom(from, [&](const BufferedMessage& m) { out.push_back(m.log_time_ns); });
  return out;
}

TEST(SnapshotBuffer, KeepsTheWindowAndHandsOutTheBytesAsPushed) {
  SnapshotBuffer b(100 * kMs, 1 << 20);
  for (std::uint64_t i = 0; i < 50; ++i) {
    const Msg m = Make(0, i * 10 * kMs, 100 + i, static_cast<std::uint8_t>(i));
    b.Push(m.view, false);
  }
  // Newest at 490 ms: everything from 390 ms on is kept, older is gone (not a drop).
  EXPECT_EQ(Times(b, 0).front(), 390 * kMs);
  EXPECT_EQ(b.messages(), 11u);
  EXPECT_EQ(b.dropped_total(), 0u);
  b.ForEachFrom(0, [](const BufferedMessage& m) {
    const auto i = static_cast<std::uint8_t>(m.log_time_ns / (10 * kMs));
    ASSERT_EQ(m.size, 100u + i);
    for (std::size_t k = 0; k < m.size; ++k) ASSERT_EQ(m.data[k], std::byte{i});
  });
  EXPECT_EQ(Times(b, 450 * kMs),
            (std::vector<std::uint64_t>{450 * kMs, 460 * kMs, 470 * kMs, 480 * kMs, 490 * kMs}));
}

TEST(SnapshotBuffer, TheByteBoundDropsTheOldestFirstAndCountsThemPerTopic) {
  // 10 messages of 100 bytes fit in 1000; the window would hold them all.
  SnapshotBuffer b(10'000 * kMs, 1000);
  for (std::uint64_t i = 0; i < 25; ++i) {
    const Msg m = Make(static_cast<std::uint32_t>(i % 2), i * kMs, 100, static_cast<std::uint8_t>(i));
    b.Push(m.view, false);
  }
  EXPECT_EQ(b.messages(), 10u);
  EXPECT_LE(b.bytes(), 1000u);
  EXPECT_EQ(b.dropped_total(), 15u);
  ASSERT_EQ(b.dropped().size(), 2u);
  EXPECT_EQ(b.dropped()[0], 8u);  // even i of 0..14
  EXPECT_EQ(b.dropped()[1], 7u);
  EXPECT_EQ(Times(b, 0).front(), 15 * kMs);
  // Payloads survive the ring's wrap-around intact.
  b.ForEachFrom(0, [](const BufferedMessage& m) {
    for (std::size_t k = 0; k < m.size; ++k) ASSERT_EQ(m.data[k], std::byte(m.log_time_ns / kMs));
  });
  // Larger than the whole bound: not kept, counted.
  const Msg huge = Make(1, 30 * kMs, 2000, 1);
  b.Push(huge.view, false);
  EXPECT_EQ(b.dropped()[1], 8u);
}

TEST(SnapshotBuffer, TheLatchedStateAtAnyTimeSurvivesEviction) {
  SnapshotBuffer b(50 * kMs, 1 << 16);
  const Msg description = Make(0, 1 * kMs, 40, 0xd);
  b.Push(description.view, true);
  const Msg estop_a = Make(1, 2 * kMs, 20, 0xa, /*instance=*/1);
  b.Push(estop_a.view, true);
  const Msg estop_b = Make(1, 3 * kMs, 20, 0xb, /*instance=*/2);
  b.Push(estop_b.view, true);
  std::vector<BufferedMessage> at_195;
  for (std::uint64_t t = 10; t <= 300; t += 10) {
    const Msg state = Make(2, t * kMs, 50, 1);
    b.Push(state.view, false);
    if (t == 200) {
      const Msg estop_a2 = Make(1, t * kMs + 1, 20, 0xe, /*instance=*/1);
      b.Push(estop_a2.view, true);
    }
    if (t == 220) {
      // Before instance 1's new value (still in the ring) it had its first (kept aside).
      at_195 = b.LatchedAt(195 * kMs);
      ASSERT_EQ(at_195.size(), 3u);
      EXPECT_EQ(at_195[1].data[0], std::byte{0xa});
      EXPECT_EQ(b.LatchedAt(205 * kMs)[2].data[0], std::byte{0xe});
    }
  }
  // The first three left the ring long ago (window 50 ms) but are the state before 260 ms.
  const auto at_260 = b.LatchedAt(260 * kMs);
  ASSERT_EQ(at_260.size(), 3u);
  EXPECT_EQ(at_260[0].topic_index, 0u);
  EXPECT_EQ(at_260[0].data[0], std::byte{0xd});
  EXPECT_EQ(at_260[1].data[0], std::byte{0xb});  // instance 2, unchanged since 3 ms
  EXPECT_EQ(at_260[2].data[0], std::byte{0xe});  // instance 1, replaced at 200 ms
  // Before the ring's oldest message the newest kept-aside sample stands in.
  const auto at_1 = b.LatchedAt(1 * kMs);
  ASSERT_EQ(at_1.size(), 3u);
  EXPECT_EQ(at_1[2].data[0], std::byte{0xe});
}

TEST(SnapshotBuffer, OnceWarmPushAllocatesNothing) {
  SnapshotBuffer b(100 * kMs, 64 * 1024);
  std::vector<Msg> messages;
  for (std::uint64_t i = 0; i < 2000; ++i) messages.push_back(Make(i % 4, i * kMs, 64 + (i * 37) % 900, 1));
  for (std::size_t i = 0; i < 1000; ++i) b.Push(messages[i].view, false);
  const long before = rover::testing::AllocationCount();
  for (std::size_t i = 1000; i < 2000; ++i) b.Push(messages[i].view, false);
  EXPECT_EQ(rover::testing::AllocationCount() - before, 0L);
  // The counter counts (so the zero above means something).
  const long probe = rover::testing::AllocationCount();
  rover::testing::AllocateOnceForTheCounter();
  EXPECT_EQ(rover::testing::AllocationCount() - probe, 1L);
  EXPECT_LE(b.bytes(), 64u * 1024u);
}

}  // namespace
}  // namespace rover::record

// A misbehaving driver's frame stream (rover/sim/frame_faults.hpp): each fault on its
// own, on a synthetic 200 Hz stream whose seq, stamp and wheel angles are known.
#include "rover/sim/frame_faults.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rover::sim {
namespace {

constexpr double kDtS = 0.005;

hw::SensorFrame MakeFrame(uint64_t seq) {
  hw::SensorFrame f;
  f.seq = seq;
  f.stamp_s = 1000.0 + kDtS * static_cast<double>(seq);  // a wall-clock-like stamp
  f.dt_s = kDtS;
  for (hw::ImuSample* imu : {&f.body_imu, &f.front_imu, &f.rear_imu}) {
    imu->valid = true;
    imu->accel_mps2 = {0.0, 0.0, 9.81};
  }
  f.wheels.valid = true;
  for (std::size_t i = 0; i < 6; ++i) {
    f.wheels.angle_rad[i] = 0.01 * static_cast<double>(seq);
    f.wheels.rate_radps[i] = 2.0;
  }
  return f;
}

double SampleTime(uint64_t seq) { return kDtS * static_cast<double>(seq); }

struct Published {
  hw::SensorFrame frame;
  double at_s;
};

// Runs `frames` frames through Corrupt, Push and Pop, draining every 0.5 ms.
std::vector<Published> RunStream(FrameFaults& faults, int frames) {
  std::vector<Published> out;
  hw::SensorFrame f;
  const double end_s = SampleTime(static_cast<uint64_t>(frames)) + 1.0;
  uint64_t next = 1;
  // Ticks counted, not summed, so that the drain times do not drift from the samples'.
  for (int tick = 0; 0.0005 * tick < end_s; ++tick) {
    const double now = 0.0005 * tick + 1e-12;
    while (next <= static_cast<uint64_t>(frames) && SampleTime(next) <= now) {
      hw::SensorFrame sample = MakeFrame(next);
      faults.Corrupt(&sample, SampleTime(next));
      faults.Push(sample, SampleTime(next));
      ++next;
    }
    while (faults.Pop(now, &f)) out.push_back({f, now});
  }
  return out;
}

TEST(FrameFaults, OffPassesEveryFrameAtOnceAndUnchanged) {
  FrameFaults faults{FrameFaultOptions{}};
  const auto out = RunStream(faults, 400);
  ASSERT_EQ(out.size(), 400u);
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].frame.seq, k + 1);
    EXPECT_EQ(out[k].frame.stamp_s, MakeFrame(k + 1).stamp_s);
    EXPECT_NEAR(out[k].at_s, SampleTime(k + 1), 1e-9);
  }
  EXPECT_EQ(faults.Stats().published, 400u);
  EXPECT_EQ(faults.Stats().corrupted, 0u);
}

TEST(FrameFaults, JitterDelaysWithinTheBoundInOrderWithStampsKept) {
  FrameFaultOptions o;
  o.jitter_s = 0.02;
  FrameFaults faults(o);
  const auto out = RunStream(faults, 2000);
  ASSERT_EQ(out.size(), 2000u);
  double sum_delay = 0.0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    ASSERT_EQ(out[k].frame.seq, k + 1);  // never reordered by jitter alone
    EXPECT_EQ(out[k].frame.stamp_s, MakeFrame(k + 1).stamp_s);
    const double delay = out[k].at_s - SampleTime(k + 1);
    // The queue is drained every 0.5 ms, and a release waits for the one ahead of it,
    // which is itself at most jitter_s late.
    EXPECT_GE(delay, -1e-9);
    EXPECT_LE(delay, o.jitter_s + 0.0005 + 1e-9);
    sum_delay += delay;
  }
  EXPECT_GT(sum_delay / 2000.0, 0.005);
}

TEST(FrameFaults, DropsTheConfiguredShare) {
  FrameFaultOptions o;
  o.drop_fraction = 0.2;
  FrameFaults faults(o);
  const auto out = RunStream(faults, 10000);
  EXPECT_NEAR(static_cast<double>(faults.Stats().dropped) / 10000.0, 0.2, 0.02);
  EXPECT_EQ(out.size() + faults.Stats().dropped, 10000u);
  for (std::size_t k = 1; k < out.size(); ++k) EXPECT_GT(out[k].frame.seq, out[k - 1].frame.seq);
}

TEST(FrameFaults, DuplicatesAreAdjacentCopies) {
  FrameFaultOptions o;
  o.duplicate_fraction = 0.1;
  FrameFaults faults(o);
  const auto out = RunStream(faults, 10000);
  EXPECT_NEAR(static_cast<double>(faults.Stats().duplicated) / 10000.0, 0.1, 0.02);
  ASSERT_EQ(out.size(), 10000u + faults.Stats().duplicated);
  uint64_t repeats = 0;
  for (std::size_t k = 1; k < out.size(); ++k) {
    ASSERT_GE(out[k].frame.seq, out[k - 1].frame.seq);
    if (out[k].frame.seq == out[k - 1].frame.seq) {
      ++repeats;
      EXPECT_EQ(out[k].frame.stamp_s, out[k - 1].frame.stamp_s);
    }
  }
  EXPECT_EQ(repeats, faults.Stats().duplicated);
}

TEST(FrameFaults, ReorderSwapsAFrameWithTheNext) {
  FrameFaultOptions o;
  o.reorder_fraction = 0.1;
  FrameFaults faults(o);
  const auto out = RunStream(faults, 10000);
  EXPECT_NEAR(static_cast<double>(faults.Stats().reordered) / 10000.0, 0.1, 0.02);
  uint64_t swaps = 0;
  std::vector<int> seen(10001, 0);
  for (std::size_t k = 0; k < out.size(); ++k) {
    ++seen[out[k].frame.seq];
    if (k > 0 && out[k].frame.seq < out[k - 1].frame.seq) {
      ++swaps;
      EXPECT_EQ(out[k].frame.seq + 1, out[k - 1].frame.seq);  // right behind its successor
    }
  }
  // Every swap is one reordered frame (a frame held at the very end may still wait).
  EXPECT_GE(swaps + 1, faults.Stats().reordered);
  EXPECT_LE(swaps, faults.Stats().reordered);
  for (uint64_t s = 1; s < 10000; ++s) EXPECT_EQ(seen[s], 1) << "seq " << s;
}

TEST(FrameFaults, StallPublishesNothingInItsWindow) {
  FrameFaultOptions o;
  o.stall_at_s = 1.0;
  o.stall_for_s = 0.5;
  FrameFaults faults(o);
  const auto out = RunStream(faults, 600);
  EXPECT_NEAR(static_cast<double>(faults.Stats().stalled), 100.0, 1.0);  // 0.5 s at 200 Hz
  ASSERT_EQ(out.size() + faults.Stats().stalled, 600u);
  for (const auto& p : out) {
    const double t = SampleTime(p.frame.seq);
    EXPECT_TRUE(t < o.stall_at_s || t >= o.stall_at_s + o.stall_for_s) << "seq " << p.frame.seq;
  }
}

TEST(FrameFaults, StuckEncoderFreezesOneWheel) {
  FrameFaultOptions o;
  o.stuck_encoder_wheel = 2;
  o.stuck_encoder_at_s = 0.5;
  FrameFaults faults(o);
  const auto out = RunStream(faults, 200);
  ASSERT_EQ(out.size(), 200u);
  uint64_t first_stuck = 1;
  while (SampleTime(first_stuck) < o.stuck_encoder_at_s) ++first_stuck;
  const double frozen = MakeFrame(first_stuck).wheels.angle_rad[2];
  for (const auto& p : out) {
    const hw::SensorFrame expected = MakeFrame(p.frame.seq);
    const bool stuck = SampleTime(p.frame.seq) >= o.stuck_encoder_at_s;
    EXPECT_EQ(p.frame.wheels.angle_rad[2], stuck ? frozen : expected.wheels.angle_rad[2]);
    EXPECT_EQ(p.frame.wheels.rate_radps[2], stuck ? 0.0 : 2.0);
    EXPECT_EQ(p.frame.wheels.angle_rad[3], expected.wheels.angle_rad[3]);
    EXPECT_TRUE(p.frame.wheels.valid);
  }
}

TEST(FrameFaults, InvalidImuInItsWindow) {
  for (const bool nan : {false, true}) {
    FrameFaultOptions o;
    o.invalid_imu = ImuChoice::kFront;
    o.invalid_imu_at_s = 0.5;
    o.invalid_imu_for_s = 0.2;
    o.imu_nan = nan;
    FrameFaults faults(o);
    const auto out = RunStream(faults, 200);
    ASSERT_EQ(out.size(), 200u);
    int hit = 0;
    for (const auto& p : out) {
      const double t = SampleTime(p.frame.seq);
      const bool in = t >= o.invalid_imu_at_s && t < o.invalid_imu_at_s + o.invalid_imu_for_s;
      EXPECT_TRUE(p.frame.body_imu.valid);
      EXPECT_TRUE(p.frame.rear_imu.valid);
      if (!in) {
        EXPECT_TRUE(p.frame.front_imu.valid);
        EXPECT_EQ(p.frame.front_imu.accel_mps2.z(), 9.81);
        continue;
      }
      ++hit;
      EXPECT_EQ(p.frame.front_imu.valid, nan);
      if (nan) {
        EXPECT_TRUE(std::isnan(p.frame.front_imu.gyro_radps.x()));
      }
    }
    EXPECT_NEAR(hit, 40, 1);
  }
}

TEST(FrameFaults, ClockStepShiftsTheStampsFromItsTime) {
  for (const double step_s : {2.0, -3.0}) {
    FrameFaultOptions o;
    o.clock_step_at_s = 1.0;
    o.clock_step_s = step_s;
    FrameFaults faults(o);
    const auto out = RunStream(faults, 400);
    ASSERT_EQ(out.size(), 400u);
    for (const auto& p : out) {
      const bool stepped = SampleTime(p.frame.seq) >= o.clock_step_at_s;
      EXPECT_DOUBLE_EQ(p.frame.stamp_s, MakeFrame(p.frame.seq).stamp_s + (stepped ? step_s : 0.0));
    }
  }
}

TEST(FrameFaults, DeterministicForASeed) {
  FrameFaultOptions o;
  o.drop_fraction = 0.1;
  o.reorder_fraction = 0.1;
  o.duplicate_fraction = 0.1;
  o.jitter_s = 0.01;
  FrameFaults a(o), b(o);
  o.seed = 2;
  FrameFaults c(o);
  const auto out_a = RunStream(a, 1000), out_b = RunStream(b, 1000), out_c = RunStream(c, 1000);
  ASSERT_EQ(out_a.size(), out_b.size());
  bool differs = out_a.size() != out_c.size();
  for (std::size_t k = 0; k < out_a.size(); ++k) {
    EXPECT_EQ(out_a[k].frame.seq, out_b[k].frame.seq);
    EXPECT_EQ(out_a[k].at_s, out_b[k].at_s);
    if (k < out_c.size() && out_c[k].frame.seq != out_a[k].frame.seq) differs = true;
  }
  EXPECT_TRUE(differs);
}

TEST(FrameFaults, AFullQueueDropsAndCounts) {
  FrameFaults faults{FrameFaultOptions{}};
  const std::size_t n = FrameFaults::kCapacity + 10;
  for (std::size_t k = 1; k <= n; ++k) faults.Push(MakeFrame(k), SampleTime(k));
  EXPECT_EQ(faults.Queued(), FrameFaults::kCapacity);
  EXPECT_EQ(faults.Stats().overflowed, 10u);
  EXPECT_EQ(faults.NextReleaseS(), SampleTime(1));
  hw::SensorFrame f;
  EXPECT_FALSE(faults.Pop(0.0, &f));  // not due yet
  ASSERT_TRUE(faults.Pop(1e9, &f));
  EXPECT_EQ(f.seq, 1u);
}

}  // namespace
}  // namespace rover::sim

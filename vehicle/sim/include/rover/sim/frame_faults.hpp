#pragma once
// What a misbehaving driver does to its sensor-frame stream (rover-sim's faults,
// docs/SIM.md), so that the vehicle's frame gate and estimator can be tested against
// it. Two stages, each fault off by default:
//
//  * Corrupt(frame, t): the content of one frame, before it is published (and before
//    the simulator's truth for it is, so truth and frame agree on stamp and seq): a
//    stuck wheel encoder, an invalid or NaN IMU, a clock step of the stamps.
//  * Push(frame, t) then Pop(now, &frame): the delivery: a stall, drops, duplicates,
//    reordering (a frame swapped with the next), publish-time jitter. Frames wait in
//    a fixed-capacity queue until their release time; a full queue drops the frame
//    (counted as overflowed).
//
// Times t are the simulator's (seconds since the start). Every random draw comes from
// one std::mt19937 seeded from FrameFaultOptions::seed, and each Push draws the same
// numbers whatever the options, so one fault's sequence does not depend on another's
// settings. No clock, no allocation after construction.
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>

#include "rover/hw/sensor_frame.hpp"

namespace rover::sim {

/// Which IMU an invalid-IMU fault hits.
enum class ImuChoice { kNone, kBody, kFront, kRear };

struct FrameFaultOptions {
  uint32_t seed = 1;
  /// Each frame is published a random 0..jitter_s after its sample time (uniform); its
  /// stamp stays the sample time. Releases never overtake each other (a late publish
  /// delays the ones behind it): reordering is its own fault.
  double jitter_s = 0.0;
  double drop_fraction = 0.0;       ///< share of frames never published, in [0, 1]
  double duplicate_fraction = 0.0;  ///< share published twice (same seq, same stamp)
  double reorder_fraction = 0.0;    ///< share held back and published after the next frame
  /// No frame is published for t in [stall_at_s, stall_at_s + stall_for_s) (they are
  /// lost, as from a driver that hung); stall_for_s = 0: off.
  double stall_at_s = 0.0;
  double stall_for_s = 0.0;
  /// Wheel `stuck_encoder_wheel` (0..5, wheel order; -1 off): from stuck_encoder_at_s on
  /// its angle keeps the value of the first frame at or after that time and its rate
  /// reads 0 (a driver's speed estimate from a frozen encoder).
  int stuck_encoder_wheel = -1;
  double stuck_encoder_at_s = 0.0;
  /// The IMU `invalid_imu` is valid = false for t in [invalid_imu_at_s, invalid_imu_at_s
  /// + invalid_imu_for_s); with imu_nan it stays valid = true but reads NaN (the case a
  /// frame gate must catch). invalid_imu_for_s = 0: off.
  ImuChoice invalid_imu = ImuChoice::kNone;
  double invalid_imu_at_s = 0.0;
  double invalid_imu_for_s = 0.0;
  bool imu_nan = false;
  /// From clock_step_at_s on, every stamp is clock_step_s later (negative: earlier): a
  /// driver's clock that jumped. 0 = off.
  double clock_step_at_s = 0.0;
  double clock_step_s = 0.0;
};

/// What the faults did so far.
struct FrameFaultStats {
  uint64_t pushed = 0;      ///< frames handed to Push
  uint64_t published = 0;   ///< frames returned by Pop (duplicates included)
  uint64_t dropped = 0;     ///< by drop_fraction
  uint64_t stalled = 0;     ///< inside the stall window
  uint64_t duplicated = 0;  ///< extra copies queued
  uint64_t reordered = 0;   ///< frames held back behind the next
  uint64_t overflowed = 0;  ///< lost because the queue was full
  uint64_t corrupted = 0;   ///< frames Corrupt changed
};

class FrameFaults {
 public:
  /// Queue capacity: 0.5 s of jitter at 400 Hz with every frame duplicated.
  static constexpr std::size_t kCapacity = 512;

  /// Precondition (ROVER_CHECK): fractions in [0, 1], durations and jitter >= 0 and
  /// finite, wheel in -1..5 (the config loader rejects other values from users).
  explicit FrameFaults(const FrameFaultOptions& options);

  /// Applies the content faults to *frame, sampled at t_s.
  void Corrupt(hw::SensorFrame* frame, double t_s);
  /// Hands a frame sampled at t_s to the delivery faults.
  void Push(const hw::SensorFrame& frame, double t_s);
  /// The next frame whose release time is <= now_s, into *out; false when none is due.
  bool Pop(double now_s, hw::SensorFrame* out);
  /// Release time of the next queued frame; +inf when the queue is empty (a frame
  /// held back for reordering waits for the next Push, not for a time).
  [[nodiscard]] double NextReleaseS() const;
  [[nodiscard]] std::size_t Queued() const { return size_; }
  [[nodiscard]] const FrameFaultStats& Stats() const { return stats_; }

 private:
  struct Pending {
    hw::SensorFrame frame;
    double release_s = 0.0;
  };
  void Enqueue(const hw::SensorFrame& frame, double release_s);

  FrameFaultOptions options_;
  std::mt19937 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::array<Pending, kCapacity> queue_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  double last_release_s_ = 0.0;
  bool holding_ = false;
  hw::SensorFrame held_;
  bool stuck_angle_known_ = false;
  double stuck_angle_rad_ = 0.0;
  FrameFaultStats stats_;
};

}  // namespace rover::sim

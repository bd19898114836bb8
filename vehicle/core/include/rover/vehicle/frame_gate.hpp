#pragma once
// What the vehicle accepts from real drivers' sensor frames (docs/DRIVERS.md "What the
// vehicle does with each fault"), before anything reaches the estimator: finite values
// in every device marked valid, a seq above the last accepted one, and a plausible time
// step. It gives each accepted frame its dt_s from the frames' own stamps, and counts
// every frame it rejects, by reason. After frames lost on the way it gives the next
// frame's IMU samples the mean rates over the whole gap, from the drivers' running
// integrals (hw::ImuSample): a sample stands only for its own period, and an impact in
// a lost frame would otherwise be lost with it (or, in the frame after the gap,
// counted over the gap). Pure: no DDS, no clock, no allocation.
#include <array>
#include <cstdint>

#include "rover/hw/sensor_frame.hpp"

namespace rover::vehicle {

struct FrameGateOptions {
  /// The drivers' frame period [s] (docs/DRIVERS.md: 200 Hz): the dt of a frame whose
  /// stamp cannot be trusted is the seq gap times this.
  double nominal_period_s = 0.005;
  /// A stamp step that is not positive, or longer than both this many nominal periods
  /// per seq step and max_sample_gap_s, is a clock step. Stamps are sample times, so
  /// delivery jitter does not move them; a driver that sampled late (its thread
  /// preempted) does, and its stamps say by how much, up to max_sample_gap_s.
  double max_period_ratio = 4.0;
  double max_sample_gap_s = 0.1;
  /// Longest dt handed to the estimator [s]: after a longer gap (a stalled driver) the
  /// frames resume with this dt instead of integrating across the gap.
  double max_dt_s = 0.05;
  /// After this many consecutive frames with a seq at or below the last accepted one,
  /// each following the other, the driver restarted: its stream is taken anew.
  int restart_after = 10;
};

/// Counts, from the start (they only grow).
struct FrameGateCounters {
  uint64_t accepted = 0;
  uint64_t rejected_nonfinite = 0;  ///< a non-finite value in a device marked valid
  uint64_t rejected_old_seq = 0;    ///< seq at or below the last accepted (duplicate, late, back)
  uint64_t missed = 0;              ///< frames never seen: the sum of the seq gaps
  uint64_t clock_steps = 0;         ///< stamps that jumped: dt from the seq gap instead
  uint64_t gaps_clamped = 0;        ///< dt longer than max_dt_s, handed over as max_dt_s
  uint64_t restarts = 0;            ///< driver restarts (seq started over)
  uint64_t gaps_bridged = 0;        ///< frames after a gap whose IMU rates came from the integrals
  uint64_t stream_first_seq = 0;    ///< seq of the first frame accepted from the current stream
};

enum class FrameVerdict { kAccepted, kNonFinite, kOldSeq };

class FrameGate {
 public:
  explicit FrameGate(FrameGateOptions options = {}) : options_(options) {}

  /// Judges `frame` (stamp_s and seq as the wire had them, dt_s ignored) and, when it
  /// is accepted, sets its dt_s (0 for the first frame, and for the first after a
  /// restart) and its `continuous` (whether dt_s came from the stamps: false for those
  /// first frames, after a clock step and after a clamped gap).
  FrameVerdict Admit(hw::SensorFrame* frame);

  [[nodiscard]] const FrameGateCounters& counters() const { return counters_; }

 private:
  [[nodiscard]] static bool Finite(const hw::SensorFrame& frame);
  /// The frame's dt_s; `from_stamps` says whether its stamps gave it (no clock step,
  /// not clamped), so that the integrals' change over it is the gap's increment.
  [[nodiscard]] double StepFor(const hw::SensorFrame& frame, bool* from_stamps);
  /// Replaces the IMU samples of a frame after a gap by the mean rates over it.
  void BridgeGap(hw::SensorFrame* frame);
  void KeepIntegrals(const hw::SensorFrame& frame);

  struct Integrals {
    bool valid = false;
    Eigen::Vector3d gyro_rad = Eigen::Vector3d::Zero();
    Eigen::Vector3d accel_mps = Eigen::Vector3d::Zero();
  };

  FrameGateOptions options_;
  FrameGateCounters counters_;
  std::array<Integrals, 3> last_integrals_{};  ///< [body, front, rear] of the last accepted frame
  bool has_last_ = false;
  uint64_t last_seq_ = 0;
  double last_stamp_s_ = 0.0;
  // Consecutive old-seq frames that follow each other (a restarted driver).
  int old_run_ = 0;
  uint64_t old_run_last_seq_ = 0;
};

}  // namespace rover::vehicle

#include "rover/vehicle/frame_gate.hpp"

#include <algorithm>
#include <cmath>

namespace rover::vehicle {
namespace {

bool FiniteImu(const hw::ImuSample& s) {
  return !s.valid || (s.gyro_radps.allFinite() && s.accel_mps2.allFinite());
}

bool FiniteJoints(const hw::JointEncoderSample& s) {
  return !s.valid || (std::isfinite(s.alpha_rad) && std::isfinite(s.beta_rad));
}

}  // namespace

bool FrameGate::Finite(const hw::SensorFrame& f) {
  if (!std::isfinite(f.stamp_s)) return false;
  if (!FiniteImu(f.body_imu) || !FiniteImu(f.front_imu) || !FiniteImu(f.rear_imu)) return false;
  if (!FiniteJoints(f.front_joints) || !FiniteJoints(f.rear_joints)) return false;
  if (f.wheels.valid) {
    for (std::size_t i = 0; i < f.wheels.angle_rad.size(); ++i) {
      if (!std::isfinite(f.wheels.angle_rad[i]) || !std::isfinite(f.wheels.rate_radps[i])) return false;
    }
  }
  return true;
}

double FrameGate::StepFor(const hw::SensorFrame& frame) {
  const uint64_t seq_gap = frame.seq - last_seq_;
  counters_.missed += seq_gap - 1;
  const double expected_s = static_cast<double>(seq_gap) * options_.nominal_period_s;
  double dt_s = frame.stamp_s - last_stamp_s_;
  // Stamps are sample times, so a frame's stamp step matches its seq step but for the
  // drivers' own sampling delays; anything beyond is the drivers' clock stepping.
  const double plausible_s = std::max(options_.max_period_ratio * expected_s, options_.max_sample_gap_s);
  if (!(dt_s > 0.0) || dt_s > plausible_s) {
    ++counters_.clock_steps;
    dt_s = expected_s;
  }
  if (dt_s > options_.max_dt_s) {
    ++counters_.gaps_clamped;
    dt_s = options_.max_dt_s;
  }
  return dt_s;
}

FrameVerdict FrameGate::Admit(hw::SensorFrame* frame) {
  if (!Finite(*frame)) {
    ++counters_.rejected_nonfinite;
    return FrameVerdict::kNonFinite;
  }
  if (has_last_ && frame->seq <= last_seq_) {
    // A restarted driver counts from its start again: a run of old seqs that follow each
    // other is a new stream, not a late frame.
    old_run_ = (old_run_ > 0 && frame->seq == old_run_last_seq_ + 1) ? old_run_ + 1 : 1;
    old_run_last_seq_ = frame->seq;
    if (old_run_ < options_.restart_after) {
      ++counters_.rejected_old_seq;
      return FrameVerdict::kOldSeq;
    }
    ++counters_.restarts;
    has_last_ = false;
  }
  old_run_ = 0;
  frame->dt_s = has_last_ ? StepFor(*frame) : 0.0;
  has_last_ = true;
  last_seq_ = frame->seq;
  last_stamp_s_ = frame->stamp_s;
  ++counters_.accepted;
  return FrameVerdict::kAccepted;
}

}  // namespace rover::vehicle

#include "rover/vehicle/frame_gate.hpp"

#include <algorithm>
#include <cmath>

namespace rover::vehicle {
namespace {

bool FiniteImu(const hw::ImuSample& s) {
  return !s.valid || (s.gyro_radps.allFinite() && s.accel_mps2.allFinite() && std::isfinite(s.sample_age_s));
}

// Beyond the full scale of any IMU a rover carries (16 g, 2000 deg/s): integrals that
// give such a mean over a gap are not the samples' sums (a driver that reset them).
constexpr double kMaxBridgedAccelMps2 = 16.0 * 9.80665;
constexpr double kMaxBridgedGyroRadps = 2000.0 * 3.14159265358979323846 / 180.0;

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

double FrameGate::StepFor(const hw::SensorFrame& frame, bool* from_stamps) {
  const uint64_t seq_gap = frame.seq - last_seq_;
  counters_.missed += seq_gap - 1;
  const double expected_s = static_cast<double>(seq_gap) * options_.nominal_period_s;
  double dt_s = frame.stamp_s - last_stamp_s_;
  *from_stamps = true;
  // Stamps are sample times, so a frame's stamp step matches its seq step but for the
  // drivers' own sampling delays; anything beyond is the drivers' clock stepping.
  const double plausible_s = std::max(options_.max_period_ratio * expected_s, options_.max_sample_gap_s);
  if (!(dt_s > 0.0) || dt_s > plausible_s) {
    ++counters_.clock_steps;
    dt_s = expected_s;
    *from_stamps = false;
  }
  if (dt_s > options_.max_dt_s) {
    ++counters_.gaps_clamped;
    dt_s = options_.max_dt_s;
    *from_stamps = false;
  }
  return dt_s;
}

void FrameGate::BridgeGap(hw::SensorFrame* frame) {
  hw::ImuSample* imus[3] = {&frame->body_imu, &frame->front_imu, &frame->rear_imu};
  bool bridged = false;
  for (std::size_t k = 0; k < 3; ++k) {
    hw::ImuSample& s = *imus[k];
    const Integrals& last = last_integrals_[k];
    if (!s.valid || !s.integrals_valid || !last.valid) continue;
    const Eigen::Vector3d gyro = (s.gyro_integral_rad - last.gyro_rad) / frame->dt_s;
    const Eigen::Vector3d accel = (s.accel_integral_mps - last.accel_mps) / frame->dt_s;
    if (!(gyro.norm() <= kMaxBridgedGyroRadps) || !(accel.norm() <= kMaxBridgedAccelMps2)) continue;
    s.gyro_radps = gyro;
    s.accel_mps2 = accel;
    bridged = true;
  }
  if (bridged) ++counters_.gaps_bridged;
}

void FrameGate::KeepIntegrals(const hw::SensorFrame& frame) {
  const hw::ImuSample* imus[3] = {&frame.body_imu, &frame.front_imu, &frame.rear_imu};
  for (std::size_t k = 0; k < 3; ++k) {
    const hw::ImuSample& s = *imus[k];
    Integrals& last = last_integrals_[k];
    last.valid =
        s.valid && s.integrals_valid && s.gyro_integral_rad.allFinite() && s.accel_integral_mps.allFinite();
    last.gyro_rad = s.gyro_integral_rad;
    last.accel_mps = s.accel_integral_mps;
  }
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
  bool from_stamps = false;
  const bool after_gap = has_last_ && frame->seq > last_seq_ + 1;
  frame->dt_s = has_last_ ? StepFor(*frame, &from_stamps) : 0.0;
  if (after_gap && from_stamps) BridgeGap(frame);
  frame->continuous = from_stamps;
  KeepIntegrals(*frame);
  if (!has_last_) counters_.stream_first_seq = frame->seq;
  has_last_ = true;
  last_seq_ = frame->seq;
  last_stamp_s_ = frame->stamp_s;
  ++counters_.accepted;
  return FrameVerdict::kAccepted;
}

}  // namespace rover::vehicle

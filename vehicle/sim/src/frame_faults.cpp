#include "rover/sim/frame_faults.hpp"

#include <cmath>
#include <limits>

#include "rover/common/status.hpp"

namespace rover::sim {
namespace {

bool InWindow(double t_s, double at_s, double for_s) {
  return for_s > 0.0 && t_s >= at_s && t_s < at_s + for_s;
}

bool IsFraction(double f) { return f >= 0.0 && f <= 1.0; }
bool IsDuration(double d) { return d >= 0.0 && std::isfinite(d); }

hw::ImuSample* ImuOf(hw::SensorFrame* frame, ImuChoice which) {
  switch (which) {
    case ImuChoice::kBody: return &frame->body_imu;
    case ImuChoice::kFront: return &frame->front_imu;
    case ImuChoice::kRear: return &frame->rear_imu;
    case ImuChoice::kNone: break;
  }
  return nullptr;
}

}  // namespace

FrameFaults::FrameFaults(const FrameFaultOptions& options) : options_(options), rng_(options.seed) {
  ROVER_CHECK(IsFraction(options.drop_fraction) && IsFraction(options.duplicate_fraction) &&
                  IsFraction(options.reorder_fraction),
              "fault fractions must be in [0, 1]");
  ROVER_CHECK(IsDuration(options.jitter_s) && IsDuration(options.stall_for_s) &&
                  IsDuration(options.invalid_imu_for_s),
              "fault durations must be finite and >= 0");
  ROVER_CHECK(std::isfinite(options.stall_at_s) && std::isfinite(options.stuck_encoder_at_s) &&
                  std::isfinite(options.invalid_imu_at_s) && std::isfinite(options.clock_step_at_s) &&
                  std::isfinite(options.clock_step_s),
              "fault times must be finite");
  ROVER_CHECK(options.stuck_encoder_wheel >= -1 && options.stuck_encoder_wheel < 6,
              "stuck encoder wheel must be -1 (off) or 0..5");
}

void FrameFaults::Corrupt(hw::SensorFrame* frame, double t_s) {
  bool changed = false;
  if (options_.stuck_encoder_wheel >= 0 && t_s >= options_.stuck_encoder_at_s) {
    const auto w = static_cast<std::size_t>(options_.stuck_encoder_wheel);
    if (!stuck_angle_known_) {
      stuck_angle_rad_ = frame->wheels.angle_rad[w];
      stuck_angle_known_ = true;
    }
    frame->wheels.angle_rad[w] = stuck_angle_rad_;
    frame->wheels.rate_radps[w] = 0.0;
    changed = true;
  }
  if (hw::ImuSample* imu = ImuOf(frame, options_.invalid_imu);
      imu != nullptr && InWindow(t_s, options_.invalid_imu_at_s, options_.invalid_imu_for_s)) {
    if (options_.imu_nan) {
      // Valid on its face: the frame gate, not the flag, has to catch it.
      imu->valid = true;
      imu->gyro_radps.setConstant(std::numeric_limits<double>::quiet_NaN());
      imu->accel_mps2.setConstant(std::numeric_limits<double>::quiet_NaN());
    } else {
      imu->valid = false;
    }
    changed = true;
  }
  if (options_.clock_step_s != 0.0 && t_s >= options_.clock_step_at_s) {
    frame->stamp_s += options_.clock_step_s;
    changed = true;
  }
  if (changed) ++stats_.corrupted;
}

void FrameFaults::Push(const hw::SensorFrame& frame, double t_s) {
  ++stats_.pushed;
  // The same four draws for every frame, whichever faults are on.
  const double u_drop = unit_(rng_);
  const double u_reorder = unit_(rng_);
  const double u_duplicate = unit_(rng_);
  const double u_jitter = unit_(rng_);
  if (InWindow(t_s, options_.stall_at_s, options_.stall_for_s)) {
    ++stats_.stalled;
    return;
  }
  if (u_drop < options_.drop_fraction) {
    ++stats_.dropped;
    return;
  }
  // A publish is late by the jitter but never before the one ahead of it.
  const double release_s = std::max(t_s + u_jitter * options_.jitter_s, last_release_s_);
  last_release_s_ = release_s;
  if (holding_) {
    // The held frame goes out right behind this one: the two are swapped on the wire.
    Enqueue(frame, release_s);
    Enqueue(held_, release_s);
    holding_ = false;
  } else if (u_reorder < options_.reorder_fraction) {
    held_ = frame;
    holding_ = true;
    ++stats_.reordered;
    return;  // a frame held back is not duplicated as well
  } else {
    Enqueue(frame, release_s);
  }
  if (u_duplicate < options_.duplicate_fraction) {
    ++stats_.duplicated;
    Enqueue(frame, release_s);
  }
}

void FrameFaults::Enqueue(const hw::SensorFrame& frame, double release_s) {
  if (size_ == kCapacity) {
    ++stats_.overflowed;
    return;
  }
  Pending& slot = queue_[(head_ + size_) % kCapacity];
  slot.frame = frame;
  slot.release_s = release_s;
  ++size_;
}

bool FrameFaults::Pop(double now_s, hw::SensorFrame* out) {
  if (size_ == 0 || queue_[head_].release_s > now_s) return false;
  *out = queue_[head_].frame;
  head_ = (head_ + 1) % kCapacity;
  --size_;
  ++stats_.published;
  return true;
}

double FrameFaults::NextReleaseS() const {
  return size_ == 0 ? std::numeric_limits<double>::infinity() : queue_[head_].release_s;
}

}  // namespace rover::sim

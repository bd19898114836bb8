#include "state_publisher.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "convert.hpp"
#include "rover/common/log.hpp"
#include "rover/common/units.hpp"

namespace rover::vehicle {
namespace {

// Every Nth state goes to rt/rover/state/decimated: N from the two rates, at least 1.
uint64_t DecimationOf(const VehicleConfig& config) {
  if (config.decimated_state_rate_hz <= 0.0) return 1;
  return std::max<uint64_t>(
      1, static_cast<uint64_t>(std::lround(config.state_rate_hz / config.decimated_state_rate_hz)));
}

}  // namespace

StatePublisher::StatePublisher(const VehicleConfig& config, VehicleEndpoints& endpoints,
                               const char* plant_kind, const Clock& clock, StateTap* tap,
                               control::Controller& controller)
    : config_(config),
      endpoints_(endpoints),
      plant_kind_(plant_kind),
      clock_(clock),
      tap_(tap),
      controller_(controller),
      decimation_(DecimationOf(config)),
      odometry_(config.geometry),
      assistance_(config),
      thread_([this] { Loop(); }) {}

StatePublisher::~StatePublisher() {
  {
    std::lock_guard<rover::PiMutex> lock(mutex_);
    stop_ = true;
  }
  ready_.notify_one();
  thread_.join();
}

// The loop's side: a copy under the lock, then a wake-up.
void StatePublisher::PostState(const CycleOutput& out) {
  {
    std::lock_guard<rover::PiMutex> lock(mutex_);
    state_.cycle = out;
    state_.stamp_ns = clock_.WallNs();
    state_.seq = ++state_seq_;
    state_pending_ = true;
  }
  ready_.notify_one();
}

void StatePublisher::PostDiagnostics(const LoopDiagnostics& diagnostics) {
  {
    std::lock_guard<rover::PiMutex> lock(mutex_);
    diag_ = diagnostics;
    diag_pending_ = true;
  }
  ready_.notify_one();
}

void StatePublisher::Loop() {
  Snapshot snap;
  LoopDiagnostics loop;
  for (;;) {
    bool state_due = false;
    bool diag_due = false;
    {
      std::unique_lock<rover::PiMutex> lock(mutex_);
      ready_.wait(lock, [&] { return state_pending_ || diag_pending_ || stop_; });
      if (!state_pending_ && !diag_pending_) return;  // stopping, all written
      if ((state_due = state_pending_)) snap = state_;
      if ((diag_due = diag_pending_)) loop = diag_;
      state_pending_ = diag_pending_ = false;
    }
    if (state_due) Write(snap);
    if (diag_due) Write(loop, snap);
  }
}

void StatePublisher::Write(Snapshot& snap) {
  ComputeMonitoring(config_, &snap.cycle);
  const CycleOutput& c = snap.cycle;
  const auto& sigma = c.estimate.gamma_sigma_rad;
  odometry_.Update({c.wheel_angle_rad, c.wheel_stamp_s, c.estimate.config,
                    std::max({sigma[0], sigma[1], sigma[2]}), c.estimate.valid, c.estimate.body_pitch_rad,
                    c.estimate.body_roll_rad, c.body_gyro_valid, c.body_gyro_radps, c.estimate.velocity_valid,
                    c.estimate.v_O_H_mps});
  if (c.estimate.inertial_restarts > inertial_restarts_) {
    inertial_restarts_ = c.estimate.inertial_restarts;
    spdlog::warn(
        "estimator: the inertial velocity was lost (every pod slipping, or every pod's path far from its "
        "axis); started again from the wheels ({} time(s) so far)",
        inertial_restarts_);
  }
  LogJointZero(c.estimate.joint_zero);
  const StateExtras extras{snap.stamp_ns, snap.seq, &odometry_.dead_reckoning()};
  ToIdl(config_, c, extras, &state_msg_);
  // What the plant publishes with this state (a simulator's truth) goes BEFORE the
  // state: when the vehicle exits right after its last state, a recorder may miss the
  // last sample of either topic, and a recorded state without its truth would be a
  // recording that cannot be scored.
  if (tap_ != nullptr) tap_->OnState(c, snap.stamp_ns);
  endpoints_.state->Write(state_msg_);
  if (endpoints_.state_decimated && snap.seq % decimation_ == 0)
    endpoints_.state_decimated->Write(state_msg_);
  if (endpoints_.ros) endpoints_.ros->PublishState(c, odometry_.dead_reckoning(), snap.stamp_ns);
  Assist(snap);
}

// Once, when the start-up calibration has looked at the joints: a rover that did not
// stand on one plane keeps the file's offsets, and its joint angles carry their change.
void StatePublisher::LogJointZero(const estimator::JointZero& zero) {
  if (joint_zero_logged_ || zero.result == estimator::JointZero::Result::kNotYet) return;
  joint_zero_logged_ = true;
  const double tilt_deg = zero.largest_tilt_rad * kRadToDeg;
  const double max_deg = config_.imu.startup_joint_zero_max_rad * kRadToDeg;
  if (zero.result == estimator::JointZero::Result::kZeroed) {
    spdlog::info(
        "IMU calibration: the joints zeroed at rest (the pods' accelerometers within {:.2f} deg of the "
        "body's)",
        tilt_deg);
  } else if (zero.by_joint_encoders) {
    spdlog::warn(
        "IMU calibration: a pod's accelerometer at rest is {:.2f} deg off what the body's and the joint "
        "encoders "
        "say, more than imu.startup_joint_zero_max_deg ({:.2f}): an encoder or an IMU is off; the joints "
        "were not "
        "zeroed and the calibration file's offsets stay",
        tilt_deg, max_deg);
  } else {
    spdlog::warn(
        "IMU calibration: a pod's accelerometer at rest is {:.2f} deg off the body's, more than "
        "imu.startup_joint_zero_max_deg ({:.2f}): not standing on one plane, so the joints were not zeroed "
        "and "
        "the calibration file's offsets stay (joint angles may be off by their change since it was made)",
        tilt_deg, max_deg);
  }
}

void StatePublisher::Assist(const Snapshot& snap) {
  const CycleOutput& c = snap.cycle;
  if (!assistance_.Observe(c) || !endpoints_.prediction) return;
  const ros::DeadReckoning& odom = odometry_.dead_reckoning();
  const double yaw = odom.yaw_rad();
  const assist::Prediction& p =
      assistance_.Predict(c, assist::Pose2{odom.position_m().x(), odom.position_m().y(), yaw});
  if (config_.assist.speed_assist) {
    controller_.SetAssistSpeedLimit(assistance_.speed_limit().vx_max_mps, assistance_.speed_limit().reason);
  }
  const assist::Warning& w = assistance_.warning();
  if (w.new_event) {
    if (w.level == assist::WarningLevel::kCritical) {
      spdlog::warn("{}", w.text.data());
    } else {
      spdlog::info("{}", w.text.data());
    }
  }
  PredictionExtras extras;
  extras.stamp_ns = clock_.WallNs();
  extras.seq = ++prediction_seq_;
  extras.state_seq = snap.seq;
  extras.memory = &assistance_.memory();
  extras.p_odom_m = odom.position_m();
  extras.yaw_rad = yaw;
  extras.warning = &w;
  extras.command = c.control.limited;
  ToIdl(config_, p, extras, &prediction_msg_);
  endpoints_.prediction->Write(prediction_msg_);
}

void StatePublisher::Write(const LoopDiagnostics& loop, const Snapshot& latest) {
  ToIdl(config_, loop, plant_kind_, ++diag_seq_, &diag_msg_);
  msg::DiagnosticValue restarts;
  restarts.key("estimator_inertial_restarts");
  restarts.value(fmt::format("{}", latest.cycle.estimate.inertial_restarts));
  diag_msg_.values().push_back(std::move(restarts));
  if (tap_ != nullptr) {
    tap_values_.clear();
    tap_->AddDiagnostics(&tap_values_);
    for (auto& [key, value] : tap_values_) {
      msg::DiagnosticValue kv;
      kv.key(key);
      kv.value(value);
      diag_msg_.values().push_back(std::move(kv));
    }
  }
  endpoints_.diagnostics->Write(diag_msg_);
  if (endpoints_.ros) {
    endpoints_.ros->PublishDiagnostics(loop, latest.cycle, plant_kind_, loop.stamp_ns);
  }
}

}  // namespace rover::vehicle

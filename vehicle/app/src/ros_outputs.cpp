#include "ros_outputs.hpp"

#include <algorithm>
#include <cmath>

#include "rover/model/model.hpp"

namespace rover::vehicle {
namespace {

namespace gm = geometry_msgs::msg::dds_;

void Fill(const ros::Transform& t, const builtin_interfaces::msg::dds_::Time_& stamp,
          gm::TransformStamped_* out) {
  out->header().stamp(stamp);
  out->header().frame_id(t.parent);
  out->child_frame_id(t.child);
  out->transform().translation().x(t.translation.x());
  out->transform().translation().y(t.translation.y());
  out->transform().translation().z(t.translation.z());
  out->transform().rotation().x(t.rotation.x());
  out->transform().rotation().y(t.rotation.y());
  out->transform().rotation().z(t.rotation.z());
  out->transform().rotation().w(t.rotation.w());
}

void Copy6x6(const Eigen::Matrix<double, 6, 6>& m, std::array<double, 36>* out) {
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) (*out)[static_cast<std::size_t>(6 * r + c)] = m(r, c);
  }
}

ros::JointInputs Joints(const CycleOutput& out) {
  // The pods as the cycle's estimate holds them (the estimator's own type).
  ros::JointInputs in{out.estimate.front, out.estimate.rear, out.wheel_angle_rad, {}};
  for (std::size_t i = 0; i < model::kNumWheels; ++i) {
    in.wheel_rate_radps[i] = out.wheel_measured_radps[static_cast<Eigen::Index>(i)];
  }
  return in;
}

}  // namespace

builtin_interfaces::msg::dds_::Time_ RosTime(int64_t stamp_ns) {
  builtin_interfaces::msg::dds_::Time_ t;
  const int64_t sec = stamp_ns >= 0 ? stamp_ns / 1000000000 : (stamp_ns - 999999999) / 1000000000;
  t.sec(static_cast<int32_t>(sec));
  t.nanosec(static_cast<uint32_t>(stamp_ns - sec * 1000000000));
  return t;
}

RosOutputs::RosOutputs(const VehicleConfig& config)
    : config_(config),
      tree_(config.geometry,
            ros::FrameNames{config.ros.odom_frame, config.ros.base_frame, config.ros.frame_prefix}) {}

Result<std::unique_ptr<RosOutputs>> RosOutputs::Create(dds::Participant& participant,
                                                       const VehicleConfig& config, int64_t stamp_ns) {
  std::unique_ptr<RosOutputs> self(new RosOutputs(config));
  using dds::Writer;
  ROVER_ASSIGN_OR_RETURN(
      self->odom_, Writer<nav_msgs::msg::dds_::Odometry_PubSubType>::Create(participant, topics::kOdom));
  ROVER_ASSIGN_OR_RETURN(self->tf_,
                         Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>::Create(participant, topics::kTf));
  ROVER_ASSIGN_OR_RETURN(self->tf_static_, Writer<tf2_msgs::msg::dds_::TFMessage_PubSubType>::Create(
                                               participant, topics::kTfStatic));
  ROVER_ASSIGN_OR_RETURN(self->joints_, Writer<sensor_msgs::msg::dds_::JointState_PubSubType>::Create(
                                            participant, topics::kJointStates));
  ROVER_ASSIGN_OR_RETURN(self->diag_, Writer<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>::Create(
                                          participant, topics::kRosDiagnostics));
  ROVER_ASSIGN_OR_RETURN(self->description_, Writer<std_msgs::msg::dds_::String_PubSubType>::Create(
                                                 participant, topics::kRobotDescription));

  const auto stamp = RosTime(stamp_ns);
  tf2_msgs::msg::dds_::TFMessage_ statics;
  for (const auto& t : self->tree_.StaticTransforms()) {
    gm::TransformStamped_ ts;
    Fill(t, stamp, &ts);
    statics.transforms().push_back(ts);
  }
  self->tf_static_->Write(statics);
  std_msgs::msg::dds_::String_ urdf;
  urdf.data(self->tree_.Urdf(config.ros.robot_name));
  self->description_->Write(urdf);
  return Result<std::unique_ptr<RosOutputs>>(std::move(self));
}

void RosOutputs::PublishState(const CycleOutput& out, const ros::DeadReckoning& odometry, int64_t stamp_ns) {
  const auto stamp = RosTime(stamp_ns);
  const ros::JointInputs joints = Joints(out);

  const std::string base = tree_.Frame(config_.ros.base_frame);
  odom_msg_.header().stamp(stamp);
  odom_msg_.header().frame_id(config_.ros.odom_frame);
  odom_msg_.child_frame_id(base);
  auto& pose = odom_msg_.pose().pose();
  pose.position().x(odometry.position_m().x());
  pose.position().y(odometry.position_m().y());
  pose.position().z(odometry.position_m().z());
  pose.orientation().x(odometry.orientation().x());
  pose.orientation().y(odometry.orientation().y());
  pose.orientation().z(odometry.orientation().z());
  pose.orientation().w(odometry.orientation().w());
  Copy6x6(odometry.PoseCovariance(), &odom_msg_.pose().covariance());
  // The twist measured now: the forward model on the newest measured wheel rates
  // (ComputeMonitoring), in base_link; lateral velocity and roll rate zero, as the
  // dead reckoning holds them (rover::ros::DeadReckoning).
  const auto& V = out.forward.V_WB_B;
  auto& tw = odom_msg_.twist().twist();
  tw.linear().x(V.linear().x());
  tw.linear().y(0.0);
  tw.linear().z(V.linear().z());
  tw.angular().x(0.0);
  tw.angular().y(V.angular().y());
  tw.angular().z(V.angular().z());
  Copy6x6(odometry.TwistCovariance(), &odom_msg_.twist().covariance());
  odom_->Write(odom_msg_);

  // TF: odom -> base_link, then the moving joints.
  const auto moving = tree_.MovingTransforms(joints);
  tf_msg_.transforms().resize(1 + moving.size());
  Fill(ros::Transform{config_.ros.odom_frame, base, odometry.position_m(), odometry.orientation()}, stamp,
       &tf_msg_.transforms()[0]);
  for (std::size_t i = 0; i < moving.size(); ++i) Fill(moving[i], stamp, &tf_msg_.transforms()[i + 1]);
  tf_->Write(tf_msg_);

  const ros::JointStateVector js = tree_.JointStates(joints);
  joints_msg_.header().stamp(stamp);
  joints_msg_.header().frame_id("");
  joints_msg_.name(js.name);
  joints_msg_.position(js.position);
  joints_msg_.velocity(js.velocity);
  joints_msg_.effort().clear();
  joints_->Write(joints_msg_);
}

void RosOutputs::PublishDiagnostics(const LoopDiagnostics& loop, const CycleOutput& latest,
                                    const char* plant_kind, int64_t stamp_ns) {
  ros::DiagnosticsInput in;
  in.hardware_id = config_.vehicle_id;
  in.loop_rate_hz = config_.loop_rate_hz;
  in.period_p50_s = loop.period_s.Percentile(50);
  in.period_p99_s = loop.period_s.Percentile(99);
  in.period_max_s = loop.period_s.Max();
  in.compute_p99_s = loop.compute_s.Percentile(99);
  in.missed_deadlines = loop.missed_deadlines - std::min(loop.missed_deadlines, previous_missed_);
  in.cycles = loop.cycles;
  const auto& c = loop.counters;
  const auto& p = previous_counters_;
  in.mode = control::ModeName(latest.control.mode);
  in.mode_detail = latest.control.detail;
  in.watchdog_stopped = latest.control.mode == control::Mode::kStoppedNoCommand;
  in.estop_latched = latest.control.estop_latched;
  in.watchdog_trips = c.watchdog_trips;
  in.source = control::SourceName(latest.control.source);
  in.command_rate_hz = loop.command_rate_hz;
  in.command_age_s = latest.control.command_age_s;
  in.rejected = (c.nonfinite + c.stale) - std::min(c.nonfinite + c.stale, p.nonfinite + p.stale);
  in.rejected_stale_cmd_vel = c.stale_cmd_vel - std::min(c.stale_cmd_vel, p.stale_cmd_vel);
  in.rejected_total = c.nonfinite + c.stale;
  in.ever_commanded = latest.control.command_age_s >= 0.0;
  in.event_driven = config_.event_driven;
  in.estimate_valid = latest.estimate.valid;
  in.front_in_contact = latest.estimate.front.in_contact;
  in.rear_in_contact = latest.estimate.rear.in_contact;
  double var = 0.0;
  for (const auto* pod : {&latest.estimate.front, &latest.estimate.rear}) {
    var = std::max({var, pod->covariance[0], pod->covariance[5]});
  }
  in.alpha_sigma_max_rad = std::sqrt(std::max(0.0, var));
  {
    const auto& sigma = latest.estimate.gamma_sigma_rad;
    in.gamma_sigma_max_rad = std::max({sigma[0], sigma[1], sigma[2]});
  }
  in.singular = latest.inverse.singular;
  in.plant_kind = plant_kind;
  in.plant_healthy = loop.plant.ok;
  in.plant_detail = loop.plant.reason;
  previous_counters_ = c;
  previous_missed_ = loop.missed_deadlines;

  diagnostic_msgs::msg::dds_::DiagnosticArray_ msg;
  msg.header().stamp(RosTime(stamp_ns));
  for (const auto& s : ros::BuildDiagnostics(in, ros::DiagnosticThresholds{}, "rover-vehicle: ")) {
    diagnostic_msgs::msg::dds_::DiagnosticStatus_ d;
    d.level(static_cast<uint8_t>(s.level));
    d.name(s.name);
    d.message(s.message);
    d.hardware_id(s.hardware_id);
    for (const auto& [k, v] : s.values) {
      diagnostic_msgs::msg::dds_::KeyValue_ kv;
      kv.key(k);
      kv.value(v);
      d.values().push_back(kv);
    }
    msg.status().push_back(d);
  }
  diag_->Write(msg);
}

}  // namespace rover::vehicle

namespace rover::vehicle {
control::CmdVel FromIdl(const geometry_msgs::msg::dds_::TwistStamped_& in) {
  control::CmdVel out = FromIdl(in.twist());
  out.stamped = true;
  out.stamp_ns = static_cast<int64_t>(in.header().stamp().sec()) * 1000000000 +
                 static_cast<int64_t>(in.header().stamp().nanosec());
  return out;
}
}  // namespace rover::vehicle

#include "rover/ros/robot_tree.hpp"

#include <cmath>
#include <sstream>

#include "rover/common/status.hpp"
#include "rover/model/spatial.hpp"

namespace rover::ros {
namespace {

constexpr std::array<const char*, model::kNumWheels> kWheelNames{
    "front_right", "front_left", "central_right", "central_left", "rear_right", "rear_left"};

// Pod of each wheel (model order) and its side: right wheels at -d y, left at +d y.
constexpr std::array<int, model::kNumWheels> kWheelPod{model::kFrontPod,   model::kFrontPod,
                                                       model::kCentralPod, model::kCentralPod,
                                                       model::kRearPod,    model::kRearPod};
double Side(std::size_t wheel) { return wheel % 2 == 0 ? -1.0 : 1.0; }
const char* PodName(int pod) {
  return pod == model::kFrontPod ? "front" : (pod == model::kRearPod ? "rear" : "central");
}

Eigen::Quaterniond AboutY(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()));
}
Eigen::Quaterniond AboutX(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()));
}

std::string Xyz(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(9);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

}  // namespace

const std::array<const char*, model::kNumWheels>& WheelNames() { return kWheelNames; }

RobotTree::RobotTree(const model::Geometry& geometry, FrameNames names)
    : geometry_(geometry), names_(std::move(names)) {
  for (const char* pod : {"front", "rear"}) {
    moving_joints_.push_back(Frame(std::string(pod) + "_pitch_joint"));
    moving_joints_.push_back(Frame(std::string(pod) + "_roll_joint"));
  }
  for (const char* w : kWheelNames) moving_joints_.push_back(Frame(std::string(w) + "_wheel_joint"));
}

std::string RobotTree::WheelLink(std::size_t wheel) const {
  ROVER_CHECK(wheel < kWheelNames.size(), "RobotTree::WheelLink: wheel must be 0..5");
  return Frame(std::string(kWheelNames[wheel]) + "_wheel_link");
}

JointStateVector RobotTree::JointStates(const JointInputs& in) const {
  JointStateVector out;
  out.name = moving_joints_;
  out.position = {in.front.alpha_rad, in.front.beta_rad, in.rear.alpha_rad, in.rear.beta_rad};
  out.velocity = {in.front.alpha_rate_radps, in.front.beta_rate_radps, in.rear.alpha_rate_radps,
                  in.rear.beta_rate_radps};
  for (std::size_t i = 0; i < model::kNumWheels; ++i) {
    out.position.push_back(in.wheel_angle_rad[i]);
    out.velocity.push_back(in.wheel_rate_radps[i]);
  }
  return out;
}

std::vector<Transform> RobotTree::MovingTransforms(const JointInputs& in) const {
  std::vector<Transform> out;
  const std::string base = Frame(names_.base);
  for (int pod : {model::kFrontPod, model::kRearPod}) {
    const std::string p = PodName(pod);
    const bool front = pod == model::kFrontPod;
    out.push_back({base, Frame(p + "_link"), geometry_.end_pod(pod).p_OJ_B,
                   AboutY(front ? in.front.alpha_rad : in.rear.alpha_rad)});
    out.push_back({Frame(p + "_link"), Frame(p + "_pod_link"), Eigen::Vector3d::Zero(),
                   AboutX(front ? in.front.beta_rad : in.rear.beta_rad)});
  }
  for (std::size_t w = 0; w < model::kNumWheels; ++w) {
    const int pod = kWheelPod[w];
    const Eigen::Vector3d side(0.0, Side(w) * geometry_.half_track_m, 0.0);
    const std::string parent =
        pod == model::kCentralPod ? base : Frame(std::string(PodName(pod)) + "_pod_link");
    const Eigen::Vector3d origin =
        (pod == model::kCentralPod ? geometry_.p_OC0_B : geometry_.end_pod(pod).p_JC_P) + side;
    out.push_back({parent, WheelLink(w), origin, AboutY(in.wheel_angle_rad[w])});
  }
  return out;
}

std::vector<Transform> RobotTree::StaticTransforms() const {
  return {{Frame(names_.base), Frame("imu_link"), Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()},
          {Frame("front_pod_link"), Frame("front_imu_link"), Eigen::Vector3d::Zero(),
           Eigen::Quaterniond::Identity()},
          {Frame("rear_pod_link"), Frame("rear_imu_link"), Eigen::Vector3d::Zero(),
           Eigen::Quaterniond::Identity()}};
}

Eigen::Vector3d RobotTree::WheelCentre_B(std::size_t wheel, const JointInputs& in) const {
  ROVER_CHECK(wheel < kWheelPod.size(), "RobotTree::WheelCentre_B: wheel must be 0..5");
  const int pod = kWheelPod[wheel];
  const double side = Side(wheel) * geometry_.half_track_m;
  if (pod == model::kCentralPod) return geometry_.p_OC0_B + Eigen::Vector3d(0.0, side, 0.0);
  const bool front = pod == model::kFrontPod;
  const Eigen::Matrix3d R_BP = model::RotY(front ? in.front.alpha_rad : in.rear.alpha_rad) *
                               model::RotX(front ? in.front.beta_rad : in.rear.beta_rad);
  const auto& g = geometry_.end_pod(pod);
  return g.p_OJ_B + R_BP * (g.p_JC_P + Eigen::Vector3d(0.0, side, 0.0));
}

std::string RobotTree::Urdf(const std::string& robot_name) const {
  const double R = geometry_.wheel_radius_m;
  const double d = geometry_.half_track_m;
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n"
    << "<!-- Generated by rover-vehicle from its geometry (config [geometry]); joint angles on "
       "rt/joint_states, frames on rt/tf. -->\n"
    << "<robot name=\"" << robot_name << "\">\n";
  const auto link = [&](const std::string& name, const std::string& visual) {
    u << "  <link name=\"" << name << "\">" << visual << "</link>\n";
  };
  const auto box = [&](const Eigen::Vector3d& at, double lx, double ly, double lz) {
    std::ostringstream v;
    v << "<visual><origin xyz=\"" << Xyz(at) << "\" rpy=\"0 0 0\"/><geometry><box size=\"" << lx << ' ' << ly
      << ' ' << lz << "\"/></geometry></visual>";
    return v.str();
  };
  const std::string wheel_visual = [&] {
    std::ostringstream v;
    v << "<visual><origin xyz=\"0 0 0\" rpy=\"1.5707963267949 0 0\"/><geometry><cylinder radius=\"" << R
      << "\" length=\"" << 0.3 * R << "\"/></geometry></visual>";
    return v.str();
  }();
  const auto joint = [&](const std::string& name, const char* type, const std::string& parent,
                         const std::string& child, const Eigen::Vector3d& xyz, const char* axis) {
    u << "  <joint name=\"" << name << "\" type=\"" << type << "\">\n"
      << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n"
      << "    <origin xyz=\"" << Xyz(xyz) << "\" rpy=\"0 0 0\"/>\n";
    if (axis != nullptr) u << "    <axis xyz=\"" << axis << "\"/>\n";
    if (std::string(type) == "revolute") {
      u << "    <limit lower=\"-1.5707963267949\" upper=\"1.5707963267949\" effort=\"0\" velocity=\"10\"/>\n";
    }
    u << "  </joint>\n";
  };
  const std::string base = Frame(names_.base);
  link(base, box(geometry_.p_OC0_B, 0.4, 2.0 * d - 0.3 * R, 0.1));
  link(Frame("imu_link"), "");
  joint(Frame("imu_joint"), "fixed", base, Frame("imu_link"), Eigen::Vector3d::Zero(), nullptr);
  for (int pod : {model::kFrontPod, model::kRearPod}) {
    const std::string p = PodName(pod);
    const auto& g = geometry_.end_pod(pod);
    link(Frame(p + "_link"), "");
    link(Frame(p + "_pod_link"), box(0.5 * g.p_JC_P, std::abs(g.p_JC_P.x()) + 0.1, 2.0 * d - 0.3 * R, 0.08));
    link(Frame(p + "_imu_link"), "");
    joint(Frame(p + "_pitch_joint"), "revolute", base, Frame(p + "_link"), g.p_OJ_B, "0 1 0");
    joint(Frame(p + "_roll_joint"), "revolute", Frame(p + "_link"), Frame(p + "_pod_link"),
          Eigen::Vector3d::Zero(), "1 0 0");
    joint(Frame(p + "_imu_joint"), "fixed", Frame(p + "_pod_link"), Frame(p + "_imu_link"),
          Eigen::Vector3d::Zero(), nullptr);
  }
  const JointInputs rest;
  for (const auto& t : MovingTransforms(rest)) {
    if (t.child.size() < 11 || t.child.compare(t.child.size() - 11, 11, "_wheel_link") != 0) continue;
    link(t.child, wheel_visual);
    joint(t.child.substr(0, t.child.size() - 5) + "_joint", "continuous", t.parent, t.child, t.translation,
          "0 1 0");
  }
  u << "</robot>\n";
  return u.str();
}

}  // namespace rover::ros

#pragma once
// Internal to rover::scene: the Foxglove message pieces every entity is built from
// (stamps, vectors, poses, colours, an empty entity in a frame).
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <string>

#include "foxglove_msgs.h"

namespace rover::scene::detail {

inline foxglove::Time ToTime(std::int64_t stamp_ns) {
  foxglove::Time t;
  if (stamp_ns < 0) stamp_ns = 0;
  t.sec(static_cast<std::uint32_t>(stamp_ns / 1'000'000'000));
  t.nsec(static_cast<std::uint32_t>(stamp_ns % 1'000'000'000));
  return t;
}

inline double Finite(double v, double fallback = 0.0) { return std::isfinite(v) ? v : fallback; }

inline foxglove::Vector3 Vec(const Eigen::Vector3d& v) {
  foxglove::Vector3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}

inline foxglove::Quaternion Quat(const Eigen::Quaterniond& q) {
  foxglove::Quaternion out;
  out.x(q.x());
  out.y(q.y());
  out.z(q.z());
  out.w(q.w());
  return out;
}

inline foxglove::ObjectPose Pose(const Eigen::Vector3d& p,
                                 const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  foxglove::ObjectPose pose;
  pose.position(Vec(p));
  pose.orientation(Quat(q));
  return pose;
}

inline foxglove::RgbaColor Rgba(double r, double g, double b, double a) {
  foxglove::RgbaColor c;
  c.r(r);
  c.g(g);
  c.b(b);
  c.a(a);
  return c;
}

inline foxglove::Point3 Point(const Eigen::Vector3d& p) {
  foxglove::Point3 out;
  out.x(p.x());
  out.y(p.y());
  out.z(p.z());
  return out;
}

inline foxglove::SceneEntity Entity(const foxglove::Time& t, const std::string& frame,
                                    const std::string& id) {
  foxglove::SceneEntity e;
  e.timestamp(t);
  e.frame_id(frame);
  e.id(id);
  e.frame_locked(true);
  return e;
}

}  // namespace rover::scene::detail

#include "run_score.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "rover/common/format.hpp"
#include "rover/common/units.hpp"
#include "rover/idl/topics.hpp"
#include "rover/mcap/reader.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::testing {
namespace {

Eigen::Vector3d P(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }
double Pitch(const msg::Quaternion& q) {  // + nose down
  const Eigen::Vector3d x = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()) * Eigen::Vector3d::UnitX();
  return -std::asin(std::clamp(x.z(), -1.0, 1.0));
}
double Yaw(const msg::Quaternion& q) {
  const Eigen::Vector3d x = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()) * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

bool WithinNoSlip(const msg::VehicleState& s, const msg::SimTruth& t) {
  for (std::size_t i = 0; i < 6; ++i) {
    const double ns = t.no_slip_wheel_rate_radps()[i];
    if (std::abs(s.wheel_rate_command_radps()[i] - ns) > std::max(0.05, 0.05 * std::abs(ns))) return false;
  }
  return true;
}

struct Streams {
  std::map<uint64_t, msg::VehicleState> states;  ///< by sensor_seq, the first of each
  std::map<uint64_t, msg::SimTruth> truths;      ///< by seq
};

bool Read(const std::string& path, const std::string& vehicle_id, Streams* streams, RunScore* score) {
  mcap::Reader reader;
  if (!reader.Open(path).ok()) return false;
  mcap::ReadMessagesOptions options;
  options.topics = {std::string(topics::kState.name), std::string(topics::kSimTruth.name)};
  const Status read = reader.ReadMessages(options, [&](const mcap::MessageView& m) {
    if (m.channel.topic == topics::kState.name) {
      msg::VehicleState s;
      if (!DecodeCdr<msg::VehicleStatePubSubType>(m, &s)) {
        ++score->undecodable;
      } else if (s.vehicle_id() == vehicle_id && s.sensor_seq() != 0) {
        streams->states.emplace(s.sensor_seq(), s);
      }
    } else {
      msg::SimTruth t;
      if (!DecodeCdr<msg::SimTruthPubSubType>(m, &t)) {
        ++score->undecodable;
      } else if (t.vehicle_id() == vehicle_id) {
        streams->truths[t.seq()] = t;
      }
    }
    return true;
  });
  return read.ok();
}

}  // namespace

bool IsDriving(const msg::VehicleState& s) {
  return s.mode() == msg::MODE_DRIVING || s.mode() == msg::MODE_DEGRADED;
}

double RunScore::worst_gamma_rms_deg() const {
  return *std::max_element(gamma.rms_deg.begin(), gamma.rms_deg.end());
}

std::string RunScore::Describe() const {
  return fmt::format(
      "gamma rms [deg] front {:.2f} central {:.2f} rear {:.2f} (max {:.1f}/{:.1f}/{:.1f}, samples "
      "{}/{}/{}; after the drive max {:.1f}/{:.1f}/{:.1f}), no-slip {:.1f} % of {} driving states, "
      "travelled {:.2f} m, pose error {:.3f} m "
      "(max {:.3f}; odometry ({:.3f}, {:.3f}, {:.3f}) m, truth ({:.3f}, {:.3f}, {:.3f}) m; pitch <= {:.1f} "
      "deg) "
      "heading {:.2f} deg "
      "over {:.2f} m, joined {}/{} states, {} truths",
      gamma.rms_deg[0], gamma.rms_deg[1], gamma.rms_deg[2], gamma.max_abs_deg[0], gamma.max_abs_deg[1],
      gamma.max_abs_deg[2], gamma.samples[0], gamma.samples[1], gamma.samples[2],
      gamma_after_drive.max_abs_deg[0], gamma_after_drive.max_abs_deg[1], gamma_after_drive.max_abs_deg[2],
      100.0 * no_slip_share(), driving, travelled_m(), position_error_m, max_position_error_m,
      odometry_displacement_m[0], odometry_displacement_m[1], odometry_displacement_m[2],
      true_displacement_m[0], true_displacement_m[1], true_displacement_m[2], max_pitch_error_deg,
      heading_error_deg, path_m, joined, states, truths);
}

RunScore ScoreRecording(const std::string& mcap_path, const std::string& vehicle_id) {
  RunScore score;
  Streams streams;
  if (!Read(mcap_path, vehicle_id, &streams, &score)) return score;
  score.states = streams.states.size();
  score.truths = streams.truths.size();
  if (streams.truths.empty()) return score;
  const uint64_t first_truth = streams.truths.begin()->first;
  score.first_truth_seq = first_truth;
  score.last_truth_seq = streams.truths.rbegin()->first;
  if (!streams.states.empty()) score.last_state_seq = streams.states.rbegin()->first;
  sim::GammaErrorAccumulator acc, acc_after;
  bool drove = false;
  double last_time = -1.0;
  bool first = true;
  Eigen::Vector3d state_p0 = Eigen::Vector3d::Zero(), truth_p0 = Eigen::Vector3d::Zero();
  Eigen::Vector3d truth_prev = Eigen::Vector3d::Zero();
  double state_yaw0 = 0.0, truth_yaw0 = 0.0;
  for (const auto& [seq, s] : streams.states) {
    if (seq < first_truth) continue;
    const auto it = streams.truths.find(seq);
    if (it == streams.truths.end()) {
      score.states_without_truth.push_back(seq);
      continue;
    }
    const msg::SimTruth& t = it->second;
    ++score.joined;
    for (double w : s.wheel_rate_command_radps()) score.nan_wheel_commands += std::isfinite(w) ? 0 : 1;
    const bool driving = IsDriving(s);
    if (driving) {
      drove = true;
      ++score.driving;
      score.no_slip += WithinNoSlip(s, t) ? 1 : 0;
    }
    if (t.sim_time_s() > last_time && (driving || drove)) {
      last_time = t.sim_time_s();
      (driving ? acc : acc_after)
          .Add(t.sim_time_s(), {t.front().gamma_rad(), t.gamma0_rad(), t.rear().gamma_rad()},
               {s.front().gamma_rad(), s.gamma0_rad(), s.rear().gamma_rad()},
               {t.in_contact()[0], t.in_contact()[1], t.in_contact()[2]});
    }
    const Eigen::Vector3d state_p = P(s.position_w_m());
    const Eigen::Vector3d truth_p = P(t.position_w_m());
    if (first) {
      first = false;
      state_p0 = state_p;
      truth_p0 = truth_prev = truth_p;
      state_yaw0 = Yaw(s.orientation_wb());
      truth_yaw0 = Yaw(t.orientation_wb());
      score.course_x_start_m = t.course_x_m();
    }
    score.path_m += (truth_p - truth_prev).norm();
    truth_prev = truth_p;
    score.course_x_end_m = t.course_x_m();
    // Both frames start at the body's start, level in heading: displacements compare.
    score.position_error_m = ((state_p - state_p0) - (truth_p - truth_p0)).norm();
    score.max_pitch_error_deg = std::max(
        score.max_pitch_error_deg, RadToDeg(std::abs(Pitch(s.orientation_wb()) - Pitch(t.orientation_wb()))));
    for (int k = 0; k < 3; ++k) {
      score.odometry_displacement_m[static_cast<std::size_t>(k)] = (state_p - state_p0)[k];
      score.true_displacement_m[static_cast<std::size_t>(k)] = (truth_p - truth_p0)[k];
    }
    score.max_position_error_m = std::max(score.max_position_error_m, score.position_error_m);
    score.heading_error_deg = RadToDeg(std::remainder(
        (Yaw(s.orientation_wb()) - state_yaw0) - (Yaw(t.orientation_wb()) - truth_yaw0), 2 * kPi));
  }
  score.gamma = acc.Summary();
  score.gamma_after_drive = acc_after.Summary();
  return score;
}

bool PlantStream::Setpoint::zero() const {
  return std::all_of(wheel_rate_radps.begin(), wheel_rate_radps.end(), [](double w) { return w == 0.0; });
}

bool PlantStream::Setpoint::finite() const {
  return std::all_of(wheel_rate_radps.begin(), wheel_rate_radps.end(),
                     [](double w) { return std::isfinite(w); });
}

uint64_t PlantStream::Counter(const std::string& key) const {
  for (const auto& [k, v] : last_diagnostics) {
    if (k == key) return std::stoull(v);
  }
  return 0;
}

PlantStream ReadPlantStream(const std::string& mcap_path) {
  PlantStream stream;
  mcap::Reader reader;
  if (!reader.Open(mcap_path).ok()) return stream;
  mcap::ReadMessagesOptions options;
  options.topics = {std::string(topics::kWheelCmd.name), std::string(topics::kSensors.name),
                    std::string(topics::kDiagnostics.name)};
  (void)reader.ReadMessages(options, [&](const mcap::MessageView& m) {
    const auto t = static_cast<int64_t>(m.message.log_time);
    if (m.channel.topic == topics::kWheelCmd.name) {
      msg::WheelCommand w;
      if (DecodeCdr<msg::WheelCommandPubSubType>(m, &w)) {
        stream.setpoints.push_back({t, w.enable(), w.wheel_rate_radps()});
      }
    } else if (m.channel.topic == topics::kSensors.name) {
      msg::SensorFrame f;
      if (DecodeCdr<msg::SensorFramePubSubType>(m, &f)) {
        bool finite = true;
        for (const msg::ImuSample* imu : {&f.imu_body(), &f.imu_front(), &f.imu_rear()}) {
          for (const msg::Vector3* v : {&imu->gyro_radps(), &imu->accel_mps2()}) {
            finite = finite && std::isfinite(v->x()) && std::isfinite(v->y()) && std::isfinite(v->z());
          }
        }
        stream.frames.push_back({t, f.seq(), f.vehicle_id(), finite});
      }
    } else {
      msg::Diagnostics d;
      if (DecodeCdr<msg::DiagnosticsPubSubType>(m, &d)) {
        stream.last_diagnostics.clear();
        for (const auto& kv : d.values()) stream.last_diagnostics.emplace_back(kv.key(), kv.value());
      }
    }
    return true;
  });
  return stream;
}

}  // namespace rover::testing

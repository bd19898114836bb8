#include "run_score.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "rover/common/format.hpp"
#include "rover/common/units.hpp"
#include "rover/idl/topics.hpp"
#include "rover/assist/stability.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/model/screws.hpp"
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

/// The force-angle measure of the true configuration of `t` [N m] (0 when not valid).
double TrueForceAngle(const model::Geometry& g, const msg::SimTruth& t) {
  model::Configuration config;
  for (auto [wire, pod] : {std::pair{&t.front(), &config.front}, std::pair{&t.rear(), &config.rear}}) {
    pod->alpha_rad = wire->alpha_rad();
    pod->beta_rad = wire->beta_rad();
    pod->gamma_rad = wire->gamma_rad();
  }
  config.gamma0_rad = t.gamma0_rad();
  const Eigen::Matrix3d R_WB = Eigen::Quaterniond(t.orientation_wb().w(), t.orientation_wb().x(),
                                                  t.orientation_wb().y(), t.orientation_wb().z())
                                   .normalized()
                                   .toRotationMatrix();
  std::array<Eigen::Vector3d, 3> p_WC{};
  std::array<Eigen::Matrix3d, 3> R_WK{};
  for (int j = 0; j < 3; ++j) {
    const model::PodFrames f = model::ComputePodFrames(g, config, j);
    p_WC[static_cast<std::size_t>(j)] = P(t.position_w_m()) + R_WB * f.X_BK.translation();
    R_WK[static_cast<std::size_t>(j)] = R_WB * f.X_BK.rotation();
  }
  const assist::ForceAngleResult fa = assist::RoverForceAngle(g, p_WC, R_WK);
  return fa.valid ? fa.measure : 0.0;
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
  const model::Geometry geometry;
  const double flat_measure = TrueForceAngle(geometry, streams.truths.begin()->second);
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
    if (flat_measure > 0.0) {
      const double stability = TrueForceAngle(geometry, t) / flat_measure;
      if (stability < score.min_true_stability) {
        score.min_true_stability = stability;
        score.min_true_stability_course_x_m = t.course_x_m();
      }
    }
    const bool driving = IsDriving(s);
    if (driving) {
      score.last_driving_mode = static_cast<int>(s.mode());
      score.last_driving_detail = s.mode_detail();
      score.last_driving_wheel_command_radps = 0.0;
      for (double w : s.wheel_rate_command_radps())
        score.last_driving_wheel_command_radps =
            std::max(score.last_driving_wheel_command_radps, std::abs(w));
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

double PredictionScore::Contact::MarginError() const {
  return margin_at_contact > 0.0 ? std::abs(margin_ahead - margin_at_contact) / margin_at_contact
                                 : std::numeric_limits<double>::infinity();
}

std::string PredictionScore::Describe() const {
  std::string out = fmt::format("{} predictions ({} valid, {:.2f} Hz, {} undecodable)", predictions, valid,
                                valid_rate_hz, undecodable);
  for (const Contact& c : contacts) {
    out += fmt::format(
        "; {} pod meets a {:.2f} m riser at {:.2f} s: announced {:.2f} s before, margin {:.3f} "
        ">= 1 s ahead, {:.3f} at contact",
        c.pod == 0 ? "central" : "rear", c.height_m, c.time_s, c.lead_s, c.margin_ahead, c.margin_at_contact);
  }
  return out;
}

namespace {

// Each message with the time the recorder received it: the one clock both plants share
// (the in-process simulator stamps its frames on its own).
struct PredictionStreams {
  std::vector<std::pair<int64_t, msg::Prediction>> predictions;  ///< of the vehicle, valid, by time
  std::vector<std::pair<int64_t, msg::SimTruth>> truths;         ///< of the vehicle, by seq
};

PredictionStreams ReadPredictionStreams(const std::string& path, const std::string& vehicle_id,
                                        PredictionScore* score) {
  PredictionStreams streams;
  std::map<uint64_t, std::pair<int64_t, msg::SimTruth>> truths;
  mcap::Reader reader;
  if (!reader.Open(path).ok()) return streams;
  mcap::ReadMessagesOptions options;
  options.topics = {std::string(topics::kPrediction.name), std::string(topics::kSimTruth.name)};
  (void)reader.ReadMessages(options, [&](const mcap::MessageView& m) {
    const auto received_ns = static_cast<int64_t>(m.message.log_time);
    if (m.channel.topic == topics::kPrediction.name) {
      msg::Prediction p;
      if (!DecodeCdr<msg::PredictionPubSubType>(m, &p)) {
        ++score->undecodable;
      } else if (p.vehicle_id() == vehicle_id) {
        ++score->predictions;
        if (p.valid()) streams.predictions.emplace_back(received_ns, p);
      }
    } else {
      msg::SimTruth t;
      if (DecodeCdr<msg::SimTruthPubSubType>(m, &t) && t.vehicle_id() == vehicle_id)
        truths[t.seq()] = {received_ns, t};
    }
    return true;
  });
  std::sort(streams.predictions.begin(), streams.predictions.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [seq, t] : truths) streams.truths.push_back(std::move(t));
  return streams;
}

/// The predictions before `contact_ns` that name a riser (height > 0) ahead of `pod`.
void ScoreContact(const std::vector<std::pair<int64_t, msg::Prediction>>& predictions, int64_t contact_ns,
                  PredictionScore::Contact* c) {
  for (const auto& [received_ns, p] : predictions) {
    if (received_ns >= contact_ns) break;
    for (const msg::RiserAhead& r : p.risers()) {
      if (r.pod() != c->pod || r.height_m() <= 0.0) continue;
      if (c->lead_s < 0.0) c->lead_s = 1e-9 * static_cast<double>(contact_ns - received_ns);
      if (received_ns <= contact_ns - 1'000'000'000) c->margin_ahead = r.climb_margin();
      c->margin_at_contact = r.climb_margin();
      c->height_m = r.height_m();
      break;
    }
  }
}

}  // namespace

PredictionScore ScorePredictions(const std::string& mcap_path, const std::string& vehicle_id) {
  PredictionScore score;
  const PredictionStreams streams = ReadPredictionStreams(mcap_path, vehicle_id, &score);
  score.valid = streams.predictions.size();
  if (score.valid >= 2) {
    // The predictions' own stamps: their rate as the vehicle made them.
    const double span_s = 1e-9 * static_cast<double>(streams.predictions.back().second.stamp_ns() -
                                                     streams.predictions.front().second.stamp_ns());
    score.valid_rate_hz = span_s > 0.0 ? static_cast<double>(score.valid - 1) / span_s : 0.0;
  }
  if (streams.truths.empty()) return score;
  const int64_t t0_ns = streams.truths.front().first;
  for (std::size_t i = 1; i < streams.truths.size(); ++i) {
    const msg::SimTruth& prev = streams.truths[i - 1].second;
    const auto& [received_ns, t] = streams.truths[i];
    // A riser: the contact angle jumps toward the face (nose-down angles: negative) by
    // more than the gamma scorer's jump (a wheel meeting a face).
    const double jump[3] = {t.gamma0_rad() - prev.gamma0_rad(), 0.0,
                            t.rear().gamma_rad() - prev.rear().gamma_rad()};
    for (const int pod : {0, 2}) {
      if (jump[pod] > -sim::GammaErrorOptions{}.jump_threshold_rad) continue;
      PredictionScore::Contact c;
      c.pod = pod;
      c.time_s = 1e-9 * static_cast<double>(received_ns - t0_ns);
      ScoreContact(streams.predictions, received_ns, &c);
      score.contacts.push_back(c);
    }
  }
  return score;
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

#include "truth_tap.hpp"

#include <fmt/format.h>

#include <cmath>
#include <mutex>

#include "rover/common/log.hpp"
#include "rover/common/units.hpp"
#include "rover/idl/topics.hpp"

namespace rover::sim_plant {
namespace {

void Set(msg::Vector3& v, double x, double y, double z) {
  v.x(x);
  v.y(y);
  v.z(z);
}

void ToIdl(const std::string& vehicle_id, const sim::GroundTruth& truth, int64_t stamp_ns, uint64_t seq,
           msg::SimTruth* out) {
  out->vehicle_id(vehicle_id);
  out->stamp_ns(stamp_ns);
  out->seq(seq);
  out->sim_time_s(truth.time_s);
  const auto end_pod = [](const model::EndPodAngles& a, msg::EndPodTruth* p) {
    p->alpha_rad(a.alpha_rad);
    p->beta_rad(a.beta_rad);
    p->gamma_rad(a.gamma_rad);
  };
  end_pod(truth.config.front, &out->front());
  end_pod(truth.config.rear, &out->rear());
  out->gamma0_rad(truth.config.gamma0_rad);
  out->central_clearance_m(truth.central_clearance_m);
  const Eigen::Vector3d p = truth.X_WB.translation();
  Set(out->position_w_m(), p.x(), p.y(), p.z());
  const Eigen::Quaterniond q(truth.X_WB.rotation());
  out->orientation_wb().w(q.w());
  out->orientation_wb().x(q.x());
  out->orientation_wb().y(q.y());
  out->orientation_wb().z(q.z());
  Set(out->twist().angular_radps(), truth.w_WB_B.x(), truth.w_WB_B.y(), truth.w_WB_B.z());
  Set(out->twist().linear_mps(), truth.v_WO_B.x(), truth.v_WO_B.y(), truth.v_WO_B.z());
  out->course_x_m(truth.course_x_m);
  // The simulator indexes pods [central, front, rear]; the wire uses the wheel order.
  // Its slip is the axle's rolled speed minus the wheels' (PodSlip); the wire's is the
  // state's convention, wheels minus axle, so that estimate and truth plot alike.
  constexpr std::array<std::size_t, 3> kWirePod{1, 0, 2};
  for (std::size_t k = 0; k < 3; ++k) {
    out->in_contact()[k] = truth.in_contact[kWirePod[k]];
    out->pod_slip_mps()[k] = -truth.slip[kWirePod[k]].longitudinal_mps;
    out->pod_yaw_slip_radps()[k] = truth.slip[kWirePod[k]].yaw_radps;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    out->no_slip_wheel_rate_radps()[i] = truth.no_slip_wheel_rates_radps[static_cast<Eigen::Index>(i)];
  }
}

}  // namespace

Result<std::unique_ptr<SimTruthTap>> SimTruthTap::Create(dds::Participant& participant,
                                                         const std::string& vehicle_id,
                                                         const sim::SimPlant& plant) {
  std::unique_ptr<SimTruthTap> self(new SimTruthTap(vehicle_id, plant));
  ROVER_ASSIGN_OR_RETURN(self->writer_,
                         dds::Writer<msg::SimTruthPubSubType>::Create(participant, topics::kSimTruth));
  return Result<std::unique_ptr<SimTruthTap>>(std::move(self));
}

SimTruthTap::~SimTruthTap() {
  const auto start = std::chrono::steady_clock::now();
  const bool acked = writer_->WaitForAcknowledgments(kFlushTimeout);
  const double waited_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (acked) {
    ROVER_LOG_DEBUG("{}: every sample acknowledged by its readers ({:.1f} ms)", topics::kSimTruth.name,
                    waited_ms);
  } else {
    ROVER_LOG_WARN(
        "{}: not every sample acknowledged by its readers within {} ms; a recorder may miss the last",
        topics::kSimTruth.name, kFlushTimeout.count());
  }
}

void SimTruthTap::OnState(const vehicle::CycleOutput& out, int64_t /*stamp_ns*/) {
  // Two states on the same frame carry the same truth: it is written once.
  if (out.sensor_seq == 0 || out.sensor_seq == last_seq_) return;
  if (!plant_.TruthOfFrame(out.sensor_seq, &truth_)) {
    ++missing_;
    return;
  }
  last_seq_ = out.sensor_seq;
  ToIdl(vehicle_id_, truth_, static_cast<int64_t>(std::llround(out.sensor_stamp_s * 1e9)), out.sensor_seq,
        &msg_);
  writer_->Write(msg_);
  Score(truth_, out);
}

void SimTruthTap::Score(const sim::GroundTruth& t, const vehicle::CycleOutput& out) {
  if (!out.estimate.valid) return;
  const model::Configuration& e = out.estimate.config;
  // Wire order [front, central, rear]; the simulator indexes [central, front, rear].
  const std::array<double, 3> truth_rad{t.config.front.gamma_rad, t.config.gamma0_rad,
                                        t.config.rear.gamma_rad};
  const std::array<double, 3> estimate_rad{e.front.gamma_rad, e.gamma0_rad, e.rear.gamma_rad};
  const std::array<bool, 3> contact{t.in_contact[1], t.in_contact[0], t.in_contact[2]};
  std::lock_guard<PiMutex> lock(mutex_);
  accumulator_.Add(t.time_s, truth_rad, estimate_rad, contact);
}

sim::GammaErrorSummary SimTruthTap::Summary() const {
  std::lock_guard<PiMutex> lock(mutex_);
  return accumulator_.Summary();
}

void SimTruthTap::AddDiagnostics(std::vector<std::pair<std::string, std::string>>* values) const {
  const sim::GammaErrorSummary s = Summary();
  values->emplace_back("sim_gamma_rms_deg_front", fmt::format("{:.3f}", s.rms_deg[0]));
  values->emplace_back("sim_gamma_rms_deg_central", fmt::format("{:.3f}", s.rms_deg[1]));
  values->emplace_back("sim_gamma_rms_deg_rear", fmt::format("{:.3f}", s.rms_deg[2]));
  values->emplace_back("sim_gamma_samples",
                       fmt::format("{} {} {}", s.samples[0], s.samples[1], s.samples[2]));
  values->emplace_back("sim_gamma_excluded",
                       fmt::format("{} {} {}", s.excluded[0], s.excluded[1], s.excluded[2]));
}

void SimTruthTap::LogSummary() const {
  const sim::GammaErrorSummary s = Summary();
  // One line, key=value, so that a test or a script can parse it.
  ROVER_LOG_INFO(
      "gamma error vs simulator truth (in-contact published states, {:.1f} s after a > {:.0f} deg truth jump "
      "excluded): rms_deg front={:.3f} central={:.3f} rear={:.3f} max_deg front={:.2f} "
      "central={:.2f} rear={:.2f} samples={}/{}/{} excluded={}/{}/{} jumps={}/{}/{}",
      accumulator_.options().exclusion_s, RadToDeg(accumulator_.options().jump_threshold_rad), s.rms_deg[0],
      s.rms_deg[1], s.rms_deg[2], s.max_abs_deg[0], s.max_abs_deg[1], s.max_abs_deg[2], s.samples[0],
      s.samples[1], s.samples[2], s.excluded[0], s.excluded[1], s.excluded[2], s.jumps[0], s.jumps[1],
      s.jumps[2]);
}

}  // namespace rover::sim_plant

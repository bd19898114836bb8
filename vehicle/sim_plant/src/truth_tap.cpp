#include "truth_tap.hpp"

#include <cmath>
#include <mutex>

#include "rover/common/format.hpp"
#include "rover/common/log.hpp"
#include "rover/common/units.hpp"
#include "rover/idl/topics.hpp"
#include "rover/sim/sim_wire.hpp"

namespace rover::sim_plant {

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
  sim::ToWire(truth_, vehicle_id_, static_cast<int64_t>(std::llround(out.sensor_stamp_s * 1e9)),
              out.sensor_seq, &msg_);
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

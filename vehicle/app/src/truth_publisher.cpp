#include "truth_publisher.hpp"

#include <fmt/format.h>

#include <mutex>

#include "convert.hpp"
#include "rover/common/log.hpp"
#include "rover/idl/topics.hpp"

namespace rover::vehicle {

Result<std::unique_ptr<SimTruthPublisher>> SimTruthPublisher::Create(dds::Participant& participant,
                                                                     const VehicleConfig& config,
                                                                     const sim::GroundTruth* truth) {
  std::unique_ptr<SimTruthPublisher> self(new SimTruthPublisher(config, truth));
  if (truth != nullptr) {  // real drivers: no truth, no topic
    ROVER_ASSIGN_OR_RETURN(self->writer_,
                           dds::Writer<msg::SimTruthPubSubType>::Create(participant, topics::kSimTruth));
  }
  return Result<std::unique_ptr<SimTruthPublisher>>(std::move(self));
}

SimTruthPublisher::~SimTruthPublisher() {
  if (!writer_) return;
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

void SimTruthPublisher::Score(const sim::GroundTruth& t, const CycleOutput& out) {
  if (truth_ == nullptr || !out.estimate.valid) return;
  const model::Configuration& e = out.estimate.config;
  // Wire order [front, central, rear]; the simulator indexes [central, front, rear].
  const std::array<double, 3> truth_rad{t.config.front.gamma_rad, t.config.gamma0_rad,
                                        t.config.rear.gamma_rad};
  const std::array<double, 3> estimate_rad{e.front.gamma_rad, e.gamma0_rad, e.rear.gamma_rad};
  const std::array<bool, 3> contact{t.in_contact[1], t.in_contact[0], t.in_contact[2]};
  std::lock_guard<PiMutex> lock(mutex_);
  accumulator_.Add(t.time_s, truth_rad, estimate_rad, contact);
}

void SimTruthPublisher::Publish(const sim::GroundTruth& truth, int64_t stamp_ns, uint64_t seq) {
  if (!writer_) return;
  ToIdl(config_, truth, stamp_ns, seq, &msg_);
  writer_->Write(msg_);
}

sim::GammaErrorSummary SimTruthPublisher::Summary() const {
  std::lock_guard<PiMutex> lock(mutex_);
  return accumulator_.Summary();
}

void SimTruthPublisher::AddDiagnostics(msg::Diagnostics* diag) const {
  if (truth_ == nullptr) return;
  const sim::GammaErrorSummary s = Summary();
  auto add = [&](const char* key, std::string value) {
    msg::DiagnosticValue kv;
    kv.key(key);
    kv.value(std::move(value));
    diag->values().push_back(std::move(kv));
  };
  add("sim_gamma_rms_deg_front", fmt::format("{:.3f}", s.rms_deg[0]));
  add("sim_gamma_rms_deg_central", fmt::format("{:.3f}", s.rms_deg[1]));
  add("sim_gamma_rms_deg_rear", fmt::format("{:.3f}", s.rms_deg[2]));
  add("sim_gamma_samples", fmt::format("{} {} {}", s.samples[0], s.samples[1], s.samples[2]));
  add("sim_gamma_excluded", fmt::format("{} {} {}", s.excluded[0], s.excluded[1], s.excluded[2]));
}

void SimTruthPublisher::LogSummary() const {
  if (truth_ == nullptr) return;
  const sim::GammaErrorSummary s = Summary();
  // One line, key=value, so that a test or a script can parse it.
  ROVER_LOG_INFO(
      "gamma error vs simulator truth (in-contact published states, {:.1f} s after a > {:.0f} deg truth jump "
      "excluded): rms_deg front={:.3f} central={:.3f} rear={:.3f} max_deg front={:.2f} "
      "central={:.2f} rear={:.2f} samples={}/{}/{} excluded={}/{}/{} jumps={}/{}/{}",
      accumulator_.options().exclusion_s,
      accumulator_.options().jump_threshold_rad * 180.0 / 3.14159265358979323846, s.rms_deg[0], s.rms_deg[1],
      s.rms_deg[2], s.max_abs_deg[0], s.max_abs_deg[1], s.max_abs_deg[2], s.samples[0], s.samples[1],
      s.samples[2], s.excluded[0], s.excluded[1], s.excluded[2], s.jumps[0], s.jumps[1], s.jumps[2]);
}

}  // namespace rover::vehicle

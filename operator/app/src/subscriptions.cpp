#include "subscriptions.hpp"

#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/idl/topics.hpp"
#include "rover/operator/convert.hpp"

namespace rover::op::app {
namespace {

namespace db = rover::dashboard;
using rover::dds::Reader;
using rover::dds::SampleMeta;

// One state sample: shared state, history and link first (under the lock),
// the log lines after it.
void OnState(Shared& shared, const std::string& id, const msg::VehicleState& s) {
  const auto& clock = rover::SystemClock::Instance();
  const int64_t mono = clock.MonotonicNs();
  const int64_t wall = clock.WallNs();
  LinkEvent event;
  std::string mode_log;
  bool estop_changed = false;
  {
    std::lock_guard<std::mutex> lock(shared.mutex);
    event = shared.link.OnState(
        mono, wall, StateLinkStamps{s.stamp_ns(), s.seq(), s.command_age_s(), s.last_command_seq()});
    shared.state = FromIdl(s);
    shared.history.Push(db::HistorySample{rover::NsToS(mono), s.sigma(), s.sigma_c()});
    if (!shared.have_mode || s.mode() != shared.last_mode) {
      mode_log = (shared.have_mode ? ModeText(shared.last_mode) + " -> " : "") + ModeText(s.mode());
      if (!s.mode_detail().empty()) mode_log += " (" + s.mode_detail() + ")";
      shared.have_mode = true;
      shared.last_mode = s.mode();
    }
    estop_changed = s.estop_latched() != shared.last_estop;
    shared.last_estop = s.estop_latched();
  }
  if (event == LinkEvent::kRestored) ROVER_LOG_INFO("link to {} restored", id);
  if (!mode_log.empty()) ROVER_LOG_INFO("vehicle {}: mode {}", id, mode_log);
  if (estop_changed) {
    ROVER_LOG_WARN("vehicle {}: e-stop {}", id, s.estop_latched() ? "LATCHED" : "released");
  }
}

// One prediction: kept with its receive time, so the dashboard can tell its age.
void OnPrediction(Shared& shared, const std::string& id, const msg::Prediction& p) {
  const int64_t mono = rover::SystemClock::Instance().MonotonicNs();
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(shared.mutex);
    first = !shared.prediction.has_prediction;
    shared.prediction = FromIdl(p);
    shared.prediction_received_mono_ns = mono;
  }
  if (first) ROVER_LOG_INFO("vehicle {}: first margin prediction (valid: {})", id, p.valid());
}

}  // namespace

Status Subscribe(rover::dds::Participant& participant, const OperatorConfig& config, Shared& shared,
                 Subscriptions* subs) {
  const std::string id = config.vehicle_id;
  const auto& state_topic = config.link.decimated_state ? topics::kStateDecimated : topics::kState;
  ROVER_ASSIGN_OR_RETURN(subs->state, Reader<msg::VehicleStatePubSubType>::Create(
                                          participant, state_topic,
                                          [&shared, id](const msg::VehicleState& s, const SampleMeta&) {
                                            if (s.vehicle_id() == id) OnState(shared, id, s);
                                          }));
  ROVER_ASSIGN_OR_RETURN(subs->description,
                         Reader<msg::VehicleDescriptionPubSubType>::Create(
                             participant, topics::kDescription,
                             [&shared, id](const msg::VehicleDescription& d, const SampleMeta&) {
                               if (d.vehicle_id() != id) return;
                               {
                                 std::lock_guard<std::mutex> lock(shared.mutex);
                                 shared.description = FromIdl(d);
                               }
                               ROVER_LOG_INFO("vehicle {}: description '{}' (terrain '{}', {} Hz state)", id,
                                              d.model_name(), d.terrain_name(), d.state_rate_hz());
                             }));
  ROVER_ASSIGN_OR_RETURN(subs->diagnostics, Reader<msg::DiagnosticsPubSubType>::Create(
                                                participant, topics::kDiagnostics,
                                                [&shared, id](const msg::Diagnostics& d, const SampleMeta&) {
                                                  if (d.vehicle_id() != id) return;
                                                  std::lock_guard<std::mutex> lock(shared.mutex);
                                                  shared.diagnostics = FromIdl(d);
                                                }));
  if (!config.link.SubscribesPrediction()) return Status::Ok();
  ROVER_ASSIGN_OR_RETURN(subs->prediction, Reader<msg::PredictionPubSubType>::Create(
                                               participant, topics::kPrediction,
                                               [&shared, id](const msg::Prediction& p, const SampleMeta&) {
                                                 if (p.vehicle_id() == id) OnPrediction(shared, id, p);
                                               }));
  return Status::Ok();
}

}  // namespace rover::op::app

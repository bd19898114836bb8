#include "dds_plant.hpp"

#include <cmath>

#include "rover/common/format.hpp"
#include "rover/hw/wire.hpp"

namespace rover::vehicle {

Result<std::unique_ptr<DdsPlant>> DdsPlant::Create(dds::Participant& participant,
                                                   const std::string& vehicle_id, double sensor_timeout_s,
                                                   FrameGateOptions gate, const Clock& clock) {
  std::unique_ptr<DdsPlant> self(new DdsPlant(vehicle_id, sensor_timeout_s, gate, clock));
  auto writer = dds::Writer<msg::WheelCommandPubSubType>::Create(participant, topics::kWheelCmd);
  if (!writer.ok()) return Status(StatusCode::kUnavailable, "DDS plant: " + writer.status().message());
  self->writer_ = std::move(writer).value();
  self->pending_.reserve(kMaxPending);
  DdsPlant* raw = self.get();
  auto reader = dds::Reader<msg::SensorFramePubSubType>::Create(
      participant, topics::kSensors,
      [raw](const msg::SensorFrame& frame, const dds::SampleMeta&) { raw->OnFrame(frame); });
  if (!reader.ok()) return Status(StatusCode::kUnavailable, "DDS plant: " + reader.status().message());
  self->reader_ = std::move(reader).value();
  return Result<std::unique_ptr<DdsPlant>>(std::move(self));
}

// The DDS listener thread.
void DdsPlant::OnFrame(const msg::SensorFrame& wire) {
  std::lock_guard<rover::PiMutex> lock(mutex_);
  if (wire.vehicle_id() != vehicle_id_) {
    ++counters_.other_vehicle;
    return;
  }
  hw::SensorFrame frame = hw::FromWire(wire);
  if (gate_.Admit(&frame) != FrameVerdict::kAccepted) return;
  // Bounded: if the loop stalls, keep the newest frames only. The gate gave the oldest
  // kept frame its dt from the one dropped before it, which the estimator never sees.
  if (pending_.size() >= kMaxPending) {
    pending_.erase(pending_.begin());
    pending_.front().continuous = false;
    ++counters_.overflowed;
  }
  pending_.push_back(frame);
  last_frame_mono_ns_ = clock_.MonotonicNs();
}

Status DdsPlant::Apply(const model::WheelRates& wheel_rates_radps, bool enable, double /*dt_s*/) {
  // The cycle never computes a non-finite rate; should one appear, the drivers get a
  // brake instead of it, and the vehicle stops on the error.
  const bool finite = wheel_rates_radps.allFinite();
  command_.vehicle_id(vehicle_id_);
  command_.stamp_ns(clock_.WallNs());
  command_.seq(++seq_);
  command_.enable(enable && finite);
  for (std::size_t i = 0; i < 6; ++i) {
    command_.wheel_rate_radps()[i] = enable && finite ? wheel_rates_radps[static_cast<Eigen::Index>(i)] : 0.0;
  }
  writer_->Write(command_);
  if (!finite) {
    std::lock_guard<rover::PiMutex> lock(mutex_);
    ++counters_.nonfinite_setpoints;
    return Status(StatusCode::kInvalidArgument, "DDS plant: a non-finite wheel rate (braked instead)");
  }
  return Status::Ok();
}

void DdsPlant::TakeSensorFrames(std::vector<hw::SensorFrame>* frames) {
  std::lock_guard<rover::PiMutex> lock(mutex_);
  frames->insert(frames->end(), pending_.begin(), pending_.end());
  pending_.clear();
}

hw::Health DdsPlant::CheckHealth() const {
  std::lock_guard<rover::PiMutex> lock(mutex_);
  if (last_frame_mono_ns_ < 0) return hw::Health::Fault("plant: no sensor frame from the drivers yet");
  if (NsToS(clock_.MonotonicNs() - last_frame_mono_ns_) > sensor_timeout_s_) {
    return hw::Health::Fault("plant: sensor frames stale (drivers silent)");
  }
  return hw::Health::Ok();
}

DdsPlant::Counters DdsPlant::counters() const {
  std::lock_guard<rover::PiMutex> lock(mutex_);
  Counters c = counters_;
  c.gate = gate_.counters();
  return c;
}

void DdsPlant::AddDiagnostics(std::vector<std::pair<std::string, std::string>>* values) const {
  const Counters c = counters();
  const auto add = [values](const char* key, uint64_t n) { values->emplace_back(key, fmt::format("{}", n)); };
  add("plant_frames_accepted", c.gate.accepted);
  add("plant_frames_rejected_nonfinite", c.gate.rejected_nonfinite);
  add("plant_frames_rejected_old_seq", c.gate.rejected_old_seq);
  add("plant_frames_missed", c.gate.missed);
  add("plant_frames_clock_steps", c.gate.clock_steps);
  add("plant_frames_gaps_clamped", c.gate.gaps_clamped);
  add("plant_frames_gaps_bridged", c.gate.gaps_bridged);
  add("plant_frames_restarts", c.gate.restarts);
  add("plant_frames_first_seq", c.gate.stream_first_seq);
  add("plant_frames_other_vehicle", c.other_vehicle);
  add("plant_frames_overflowed", c.overflowed);
  add("plant_setpoints_nonfinite", c.nonfinite_setpoints);
}

namespace {

/// rt/rover/diagnostics gets the DDS plant's counters through the state tap.
class DdsPlantTap final : public StateTap {
 public:
  explicit DdsPlantTap(const DdsPlant& plant) : plant_(plant) {}
  void OnState(const CycleOutput& /*out*/, int64_t /*stamp_ns*/) override {}
  void AddDiagnostics(std::vector<std::pair<std::string, std::string>>* values) const override {
    plant_.AddDiagnostics(values);
  }

 private:
  const DdsPlant& plant_;
};

}  // namespace

Result<PlantSetup> MakeDdsPlant(const PlantContext& context) {
  if (context.participant == nullptr) {
    return Status(StatusCode::kInvalidArgument, "the DDS plant needs a DDS participant");
  }
  FrameGateOptions gate;
  gate.nominal_period_s = 1.0 / context.config.frame_rate_hz;
  auto plant = DdsPlant::Create(*context.participant, context.config.vehicle_id,
                                context.config.sensor_timeout_s, gate, context.clock);
  if (!plant.ok()) return plant.status();
  PlantSetup setup;
  setup.tap = std::make_unique<DdsPlantTap>(**plant);
  setup.plant = std::move(plant).value();
  return Result<PlantSetup>(std::move(setup));
}

}  // namespace rover::vehicle

#include "dds_plant.hpp"

#include "rover/hw/wire.hpp"

namespace rover::vehicle {

Result<std::unique_ptr<DdsPlant>> DdsPlant::Create(dds::Participant& participant,
                                                   const std::string& vehicle_id, double sensor_timeout_s,
                                                   const Clock& clock) {
  std::unique_ptr<DdsPlant> self(new DdsPlant(vehicle_id, sensor_timeout_s, clock));
  auto writer = dds::Writer<msg::WheelCommandPubSubType>::Create(participant, topics::kWheelCmd);
  if (!writer.ok()) return Status(StatusCode::kUnavailable, "DDS plant: " + writer.status().message());
  self->writer_ = std::move(writer).value();
  DdsPlant* raw = self.get();
  auto reader = dds::Reader<msg::SensorFramePubSubType>::Create(
      participant, topics::kSensors, [raw](const msg::SensorFrame& frame, const dds::SampleMeta&) {
        if (frame.vehicle_id() != raw->vehicle_id_) return;
        std::lock_guard<rover::PiMutex> lock(raw->mutex_);
        // Bounded: if the loop stalls, keep the newest frames only.
        if (raw->pending_.size() >= 64) raw->pending_.erase(raw->pending_.begin());
        raw->pending_.push_back(hw::FromWire(frame));
        raw->last_frame_mono_ns_ = raw->clock_.MonotonicNs();
      });
  if (!reader.ok()) return Status(StatusCode::kUnavailable, "DDS plant: " + reader.status().message());
  self->reader_ = std::move(reader).value();
  self->pending_.reserve(64);
  return Result<std::unique_ptr<DdsPlant>>(std::move(self));
}

void DdsPlant::Apply(const model::WheelRates& wheel_rates_radps, bool enable, double /*dt_s*/) {
  command_.vehicle_id(vehicle_id_);
  command_.stamp_ns(clock_.WallNs());
  command_.seq(++seq_);
  command_.enable(enable);
  for (std::size_t i = 0; i < 6; ++i) {
    command_.wheel_rate_radps()[i] = enable ? wheel_rates_radps[static_cast<Eigen::Index>(i)] : 0.0;
  }
  writer_->Write(command_);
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

}  // namespace rover::vehicle

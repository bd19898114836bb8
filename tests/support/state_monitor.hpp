#pragma once
// An in-test subscriber to rt/rover/state that keeps every sample, for assertions
// on what the vehicle process published.
#include <mutex>
#include <string>
#include <vector>

#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::testing {

class StateMonitor {
 public:
  StateMonitor(dds::Participant& participant, std::string vehicle_id) : vehicle_id_(std::move(vehicle_id)) {
    auto reader = dds::Reader<msg::VehicleStatePubSubType>::Create(
        participant, topics::kState, [this](const msg::VehicleState& s, const dds::SampleMeta& meta) {
          if (s.vehicle_id() != vehicle_id_) return;
          std::lock_guard<std::mutex> lock(mutex_);
          states_.push_back(s);
          received_ns_.push_back(meta.reception_timestamp_ns);
        });
    if (reader.ok()) reader_ = std::move(reader).value();
  }
  bool ok() const { return reader_ != nullptr; }
  std::vector<msg::VehicleState> Snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return states_;
  }
  std::size_t Count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return states_.size();
  }
  bool HasLatest(msg::VehicleState* out) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (states_.empty()) return false;
    *out = states_.back();
    return true;
  }

 private:
  std::string vehicle_id_;
  mutable std::mutex mutex_;
  std::vector<msg::VehicleState> states_;
  std::vector<int64_t> received_ns_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> reader_;
};

inline double MaxAbsWheelCommand(const msg::VehicleState& s) {
  double m = 0.0;
  for (double w : s.wheel_rate_command_radps()) m = std::max(m, std::abs(w));
  return m;
}

}  // namespace rover::testing

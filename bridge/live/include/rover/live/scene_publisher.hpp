#pragma once
// rt/rover/state + rt/rover/description + rt/rover/prediction -> the scene topics
// (rt/rover/scene/*), on DDS: the pure scene::SceneBuilder (bridge/scene) between three
// typed readers and two typed writers. It runs in the bridge, not the vehicle: the vehicle's loop stays free
// of visualisation work, and the scene exists wherever a bridge serves or records (docs/LIVE.md).
#include <cstdint>
#include <memory>
#include <mutex>

#include "foxglove_msgsPubSubTypes.h"
#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/dds/participant.hpp"
#include "rover/scene/scene.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::live {

class ScenePublisher {
 public:
  /// Transforms follow every state sample; a SceneUpdate goes out at most at rate_hz
  /// (0 = with every state) and carries the newest prediction's entities too. The reason there is none: the
  /// first endpoint Fast DDS refused (kInternal).
  [[nodiscard]] static Result<std::unique_ptr<ScenePublisher>> Create(dds::Participant& participant,
                                                                      double rate_hz);
  /// Readers first: no callback may run into deleted writers.
  ~ScenePublisher();
  ScenePublisher(const ScenePublisher&) = delete;
  ScenePublisher& operator=(const ScenePublisher&) = delete;

 private:
  ScenePublisher() = default;
  void OnState(const rover::msg::VehicleState& s);
  void OnPrediction(const rover::msg::Prediction& p);

  std::mutex mutex_;
  scene::SceneBuilder builder_;
  std::int64_t period_ns_ = 0;
  std::int64_t last_update_ns_ = 0;
  std::unique_ptr<dds::Writer<foxglove::FrameTransformsPubSubType>> transforms_;
  std::unique_ptr<dds::Writer<foxglove::SceneUpdatePubSubType>> update_;
  std::unique_ptr<dds::Reader<rover::msg::VehicleDescriptionPubSubType>> description_;
  std::unique_ptr<dds::Reader<rover::msg::VehicleStatePubSubType>> state_;
  std::unique_ptr<dds::Reader<rover::msg::PredictionPubSubType>> prediction_;
};

}  // namespace rover::live

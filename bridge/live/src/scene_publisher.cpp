#include "rover/live/scene_publisher.hpp"

#include "rover/idl/topics.hpp"

namespace rover::live {

Result<std::unique_ptr<ScenePublisher>> ScenePublisher::Create(dds::Participant& participant,
                                                               double rate_hz) {
  std::unique_ptr<ScenePublisher> self(new ScenePublisher());
  ScenePublisher* p = self.get();
  p->period_ns_ = rate_hz > 0.0 ? static_cast<std::int64_t>(1e9 / rate_hz) : 0;
  ROVER_ASSIGN_OR_RETURN(p->transforms_, dds::Writer<foxglove::FrameTransformsPubSubType>::Create(
                                             participant, topics::kSceneTransforms));
  ROVER_ASSIGN_OR_RETURN(
      p->update_, dds::Writer<foxglove::SceneUpdatePubSubType>::Create(participant, topics::kSceneUpdate));
  ROVER_ASSIGN_OR_RETURN(p->description_,
                         dds::Reader<rover::msg::VehicleDescriptionPubSubType>::Create(
                             participant, topics::kDescription,
                             [p](const rover::msg::VehicleDescription& d, const dds::SampleMeta&) {
                               std::lock_guard<std::mutex> lock(p->mutex_);
                               p->builder_.SetDescription(d);
                             }));
  ROVER_ASSIGN_OR_RETURN(
      p->state_, dds::Reader<rover::msg::VehicleStatePubSubType>::Create(
                     participant, topics::kState,
                     [p](const rover::msg::VehicleState& s, const dds::SampleMeta&) { p->OnState(s); }));
  ROVER_ASSIGN_OR_RETURN(p->prediction_, dds::Reader<rover::msg::PredictionPubSubType>::Create(
                                             participant, topics::kPrediction,
                                             [p](const rover::msg::Prediction& m, const dds::SampleMeta&) {
                                               p->OnPrediction(m);
                                             }));
  return Result<std::unique_ptr<ScenePublisher>>(std::move(self));
}

ScenePublisher::~ScenePublisher() {
  prediction_.reset();
  state_.reset();
  description_.reset();
}

void ScenePublisher::OnState(const rover::msg::VehicleState& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  transforms_->Write(builder_.Transforms(s));
  if (period_ns_ > 0 && s.stamp_ns() - last_update_ns_ < period_ns_ && s.stamp_ns() >= last_update_ns_)
    return;
  last_update_ns_ = s.stamp_ns();
  update_->Write(builder_.Update(s));
}

void ScenePublisher::OnPrediction(const rover::msg::Prediction& p) {
  std::lock_guard<std::mutex> lock(mutex_);
  builder_.SetPrediction(p);  // drawn with the next scene update
}

}  // namespace rover::live

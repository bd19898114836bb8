#pragma once
// The vehicle-side subscriptions of rover-operator: state (link health,
// history, mode and e-stop logs), description, diagnostics and the margin
// prediction, all filtered by vehicle_id, writing into Shared.
#include <memory>
#include <string>

#include "app_state.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover_msgsPubSubTypes.h"

namespace rover::op::app {

struct Subscriptions {
  std::unique_ptr<rover::dds::Reader<msg::VehicleStatePubSubType>> state;
  std::unique_ptr<rover::dds::Reader<msg::VehicleDescriptionPubSubType>> description;
  std::unique_ptr<rover::dds::Reader<msg::DiagnosticsPubSubType>> diagnostics;
  std::unique_ptr<rover::dds::Reader<msg::PredictionPubSubType>> prediction;
};

/// All four readers, or the reader's error. `shared` must outlive *subs.
[[nodiscard]] Status Subscribe(rover::dds::Participant& participant, const OperatorConfig& config,
                               Shared& shared, Subscriptions* subs);

}  // namespace rover::op::app

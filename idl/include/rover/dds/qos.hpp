#pragma once
// The one home of the mapping between the stack's QoS vocabulary (rover/idl/topics.hpp)
// and Fast DDS QoS, in both directions:
//   * the policy kinds, enum for enum (ToFastDds / FromFastDds): every endpoint that sets
//     or reads reliability and durability goes through them, the typed endpoints here as
//     much as the bridge's recorder (discovered writers, its readers) and player;
//   * a whole QosSpec, the QoS of a row of topics::kTopics (WriterQos / ReaderQos).
// Endpoints with needs of their own (the recorder's and player's KEEP_ALL histories and
// resource limits) start from the kinds and add their own policies where they are made.
#include <fastdds/dds/core/policy/QosPolicies.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "rover/idl/topics.hpp"

namespace rover::dds {

[[nodiscard]] eprosima::fastdds::dds::ReliabilityQosPolicyKind ToFastDds(topics::Reliability reliability);
/// Each durability as the Fast DDS kind of the same name. A caller that cannot offer one
/// (the player keeps nothing past its own run) chooses another value before it asks.
[[nodiscard]] eprosima::fastdds::dds::DurabilityQosPolicyKind ToFastDds(topics::Durability durability);
[[nodiscard]] topics::Reliability FromFastDds(eprosima::fastdds::dds::ReliabilityQosPolicyKind kind);
[[nodiscard]] topics::Durability FromFastDds(eprosima::fastdds::dds::DurabilityQosPolicyKind kind);

[[nodiscard]] eprosima::fastdds::dds::DataWriterQos WriterQos(const topics::QosSpec& spec);
[[nodiscard]] eprosima::fastdds::dds::DataReaderQos ReaderQos(const topics::QosSpec& spec);

/// The name of the participant's bulk flow controller (ParticipantOptions::
/// bulk_limit_bytes_per_s).
inline constexpr const char* kBulkFlowController = "roverlink_bulk";
/// WriterQos(spec) published asynchronously through the bulk flow controller: for large
/// samples (dashboard frames) on a slow link, so that they go out in small packets at a
/// capped rate and a small sample of another writer never waits behind a whole one.
/// Only on a participant made with bulk_limit_bytes_per_s > 0.
[[nodiscard]] eprosima::fastdds::dds::DataWriterQos BulkWriterQos(const topics::QosSpec& spec);

}  // namespace rover::dds

#include "rover/dds/qos.hpp"

namespace rover::dds {
namespace fdds = eprosima::fastdds::dds;

fdds::ReliabilityQosPolicyKind ToFastDds(topics::Reliability reliability) {
  return reliability == topics::Reliability::kReliable ? fdds::RELIABLE_RELIABILITY_QOS
                                                       : fdds::BEST_EFFORT_RELIABILITY_QOS;
}

fdds::DurabilityQosPolicyKind ToFastDds(topics::Durability durability) {
  switch (durability) {
    case topics::Durability::kVolatile: return fdds::VOLATILE_DURABILITY_QOS;
    case topics::Durability::kTransientLocal: return fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    case topics::Durability::kTransient: return fdds::TRANSIENT_DURABILITY_QOS;
    case topics::Durability::kPersistent: return fdds::PERSISTENT_DURABILITY_QOS;
  }
  return fdds::VOLATILE_DURABILITY_QOS;
}

topics::Reliability FromFastDds(fdds::ReliabilityQosPolicyKind kind) {
  return kind == fdds::RELIABLE_RELIABILITY_QOS ? topics::Reliability::kReliable
                                                : topics::Reliability::kBestEffort;
}

topics::Durability FromFastDds(fdds::DurabilityQosPolicyKind kind) {
  switch (kind) {
    case fdds::TRANSIENT_LOCAL_DURABILITY_QOS: return topics::Durability::kTransientLocal;
    case fdds::TRANSIENT_DURABILITY_QOS: return topics::Durability::kTransient;
    case fdds::PERSISTENT_DURABILITY_QOS: return topics::Durability::kPersistent;
    default: return topics::Durability::kVolatile;
  }
}

namespace {
template <class Qos>
void Apply(const topics::QosSpec& spec, Qos* qos) {
  qos->reliability().kind = ToFastDds(spec.reliability);
  qos->durability().kind = ToFastDds(spec.durability);
  qos->history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  qos->history().depth = spec.history_depth;
  if (spec.deadline_s > 0.0) {
    qos->deadline().period = eprosima::fastrtps::Duration_t(spec.deadline_s);
  }
}
}  // namespace

fdds::DataWriterQos WriterQos(const topics::QosSpec& spec) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  Apply(spec, &qos);
  // Preallocated payloads with realloc: the generated types hold strings/sequences.
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (spec.reliability == topics::Reliability::kReliable && spec.heartbeat_period_s > 0.0) {
    qos.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(spec.heartbeat_period_s);
  }
  return qos;
}

fdds::DataWriterQos BulkWriterQos(const topics::QosSpec& spec) {
  fdds::DataWriterQos qos = WriterQos(spec);
  qos.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
  qos.publish_mode().flow_controller_name = kBulkFlowController;
  return qos;
}

fdds::DataReaderQos ReaderQos(const topics::QosSpec& spec) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  Apply(spec, &qos);
  qos.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return qos;
}

}  // namespace rover::dds

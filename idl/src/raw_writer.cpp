#include "rover/dds/raw_writer.hpp"

namespace rover::dds {

Result<std::unique_ptr<RawWriter>> RawWriter::Create(Participant& participant, const std::string& topic_name,
                                                     const std::string& type_name, bool keyed,
                                                     const eprosima::fastdds::dds::DataWriterQos& qos) {
  auto* type = new RawType(type_name, keyed);
  // Read before GetTopic: the participant deletes `type` when the name is registered already.
  const bool exact_keys = type->has_typed_key();
  auto* topic = participant.GetTopic(topic_name, type);
  if (topic == nullptr) {
    return Status(StatusCode::kInternal, topic_name + ": cannot create the topic with type " + type_name);
  }
  ROVER_ASSIGN_OR_RETURN(auto endpoint, WriterEndpoint::Create(participant, topic, qos));
  return Result<std::unique_ptr<RawWriter>>(
      std::unique_ptr<RawWriter>(new RawWriter(std::move(endpoint), exact_keys)));
}

}  // namespace rover::dds

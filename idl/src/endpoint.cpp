#include "rover/dds/endpoint.hpp"

namespace rover::dds {
namespace fdds = eprosima::fastdds::dds;

Result<std::unique_ptr<WriterEndpoint>> WriterEndpoint::Create(Participant& participant, fdds::Topic* topic,
                                                               const fdds::DataWriterQos& qos) {
  std::unique_ptr<WriterEndpoint> self(new WriterEndpoint(participant));
  self->listener_.topic_name = topic->get_name();
  self->writer_ = participant.publisher()->create_datawriter(topic, qos, &self->listener_);
  if (self->writer_ == nullptr) {
    return Status(StatusCode::kInternal, "cannot create a writer on " + self->listener_.topic_name);
  }
  return Result<std::unique_ptr<WriterEndpoint>>(std::move(self));
}

Result<std::unique_ptr<WriterEndpoint>> WriterEndpoint::Create(Participant& participant, fdds::Topic* topic,
                                                               const topics::QosSpec& qos) {
  return Create(participant, topic, WriterQos(qos));
}

fdds::DataReader* CreateDataReader(Participant& participant, fdds::Topic* topic, const topics::QosSpec& qos,
                                   fdds::DataReaderListener* listener) {
  return participant.subscriber()->create_datareader(topic, ReaderQos(qos), listener);
}

WriterEndpoint::~WriterEndpoint() {
  if (writer_ == nullptr) return;
  writer_->set_listener(nullptr);
  participant_.publisher()->delete_datawriter(writer_);
}

bool WriterEndpoint::WaitForAcknowledgments(std::chrono::milliseconds timeout) const {
  const auto ms = static_cast<double>(timeout.count());
  return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(ms / 1000.0)) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

bool WriterEndpoint::WaitForReaders(int count, std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (MatchedReaders() < count) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void WriterEndpoint::Listener::on_publication_matched(fdds::DataWriter* /*writer*/,
                                                      const fdds::PublicationMatchedStatus& s) {
  matched.store(s.current_count);
  // Discovery problems (domain, QoS, security) show here first.
  ROVER_LOG_DEBUG("writer {}: {} a reader, {} matched now", topic_name,
                  s.current_count_change > 0 ? "matched" : "lost", s.current_count);
}

}  // namespace rover::dds

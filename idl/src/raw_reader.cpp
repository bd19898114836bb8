#include "rover/dds/raw_reader.hpp"

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>

#include <exception>
#include <utility>

#include "rover/common/log.hpp"

namespace rover::dds {
namespace fdds = eprosima::fastdds::dds;

Result<std::unique_ptr<RawReader>> RawReader::Create(Participant& participant, const std::string& topic_name,
                                                     const std::string& type_name, bool keyed,
                                                     const fdds::DataReaderQos& qos, SampleCallback on_sample,
                                                     MatchedCallback on_matched, LostCallback on_lost) {
  auto* topic = participant.GetTopic(topic_name, new RawType(type_name, keyed));
  if (topic == nullptr) {
    return Status(StatusCode::kInternal, topic_name + ": cannot create the topic with type " + type_name);
  }
  std::unique_ptr<RawReader> self(new RawReader(participant, topic_name, std::move(on_sample),
                                                std::move(on_matched), std::move(on_lost)));
  self->reader_ = participant.subscriber()->create_datareader(topic, qos, &self->listener_);
  if (self->reader_ == nullptr)
    return Status(StatusCode::kInternal, "cannot create a reader on " + topic_name);
  return Result<std::unique_ptr<RawReader>>(std::move(self));
}

RawReader::RawReader(Participant& participant, std::string topic_name, SampleCallback on_sample,
                     MatchedCallback on_matched, LostCallback on_lost)
    : participant_(participant) {
  listener_.topic_name = std::move(topic_name);
  listener_.on_sample = std::move(on_sample);
  listener_.on_matched = std::move(on_matched);
  listener_.on_lost = std::move(on_lost);
}

RawReader::~RawReader() {
  if (reader_ == nullptr) return;
  reader_->set_listener(nullptr);
  participant_.subscriber()->delete_datareader(reader_);
}

void RawReader::Listener::on_data_available(fdds::DataReader* reader) {
  RawSample sample;
  fdds::SampleInfo info;
  while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    const RawSampleInfo raw_info{{ToNs(info.source_timestamp), ToNs(info.reception_timestamp)},
                                 info.instance_handle};
    try {
      on_sample(sample, raw_info);
    } catch (const std::exception& e) {
      ROVER_LOG_ERROR("{}: sample handler failed: {}", topic_name, e.what());
    } catch (...) {
      ROVER_LOG_ERROR("{}: sample handler failed with a non-standard exception", topic_name);
    }
  }
}

void RawReader::Listener::on_subscription_matched(fdds::DataReader* /*reader*/,
                                                  const fdds::SubscriptionMatchedStatus& s) {
  matched.store(s.current_count);
  ROVER_LOG_DEBUG("reader {}: {} a writer, {} matched now", topic_name,
                  s.current_count_change > 0 ? "matched" : "lost", s.current_count);
  if (on_matched) on_matched(s.current_count);
}

void RawReader::Listener::on_sample_lost(fdds::DataReader* /*reader*/, const fdds::SampleLostStatus& s) {
  ROVER_LOG_DEBUG("reader {}: {} samples lost ({} in all)", topic_name, s.total_count_change, s.total_count);
  if (on_lost && s.total_count_change > 0) on_lost(s.total_count_change);
}

bool RejectionLosesTheSample(fdds::ReliabilityQosPolicyKind reliability,
                             fdds::SampleRejectedStatusKind reason) {
  if (reason == fdds::NOT_REJECTED) return false;
  return reliability != fdds::RELIABLE_RELIABILITY_QOS || reason == fdds::REJECTED_BY_INSTANCES_LIMIT;
}

// Fast DDS calls this once per refused sample, so last_reason is that sample's reason.
void RawReader::Listener::on_sample_rejected(fdds::DataReader* reader,
                                             const eprosima::fastrtps::SampleRejectedStatus& s) {
  const bool lost = RejectionLosesTheSample(reader->get_qos().reliability().kind, s.last_reason);
  ROVER_LOG_DEBUG("reader {}: {} samples rejected ({} in all), {}", topic_name, s.total_count_change,
                  s.total_count, lost ? "lost" : "to be sent again");
  if (lost && on_lost && s.total_count_change > 0) on_lost(static_cast<int>(s.total_count_change));
}

}  // namespace rover::dds

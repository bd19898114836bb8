#pragma once
// Typed RAII DDS endpoints over fastddsgen's generated PubSubTypes, on an untyped
// WriterEndpoint that the raw writer (rover/dds/raw_writer.hpp) shares.
//
//   auto writer = dds::Writer<rover::msg::VehicleStatePubSubType>::Create(participant, topics::kState);
//   if (!writer.ok()) return writer.status();     // a Result (docs/ERRORS.md)
//   (*writer)->Write(state);
//
//   auto reader = dds::Reader<rover::msg::BodyTwistCommandPubSubType>::Create(
//       participant, topics::kRoverCmd,
//       [&](const rover::msg::BodyTwistCommand& cmd, const dds::SampleMeta& meta) {...});
//
// Callbacks run on Fast DDS's listener thread. No exception ever escapes into
// Fast DDS: a throwing callback is logged and counted, the sample is dropped.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "rover/common/log.hpp"
#include "rover/common/status.hpp"
#include "rover/dds/participant.hpp"
#include "rover/dds/qos.hpp"
#include "rover/idl/topics.hpp"

namespace rover::dds {

/// What a reader knows about a sample besides its data.
struct SampleMeta {
  int64_t source_timestamp_ns = 0;     ///< writer's clock when written (Unix epoch)
  int64_t reception_timestamp_ns = 0;  ///< reader's clock when received (Unix epoch)
};

inline int64_t ToNs(const eprosima::fastrtps::rtps::Time_t& t) {
  return static_cast<int64_t>(t.seconds()) * 1'000'000'000 + static_cast<int64_t>(t.nanosec());
}

/// A DataWriter of any type and the number of readers it matched: the untyped part that
/// every writer of the stack shares, the typed Writer below as much as RawWriter
/// (rover/dds/raw_writer.hpp), so that matching, waiting and teardown exist once.
class WriterEndpoint {
 public:
  /// The writer on `topic` (a topic of the participant), or kInternal "cannot create a
  /// writer on <topic>" when Fast DDS refuses it.
  [[nodiscard]] static Result<std::unique_ptr<WriterEndpoint>> Create(
      Participant& participant, eprosima::fastdds::dds::Topic* topic,
      const eprosima::fastdds::dds::DataWriterQos& qos);
  /// The same with the QoS of a row of the topic table (WriterQos(qos)), made here
  /// rather than in the caller: Fast DDS's QoS classes are all inline, and every source
  /// that builds one compiles them.
  [[nodiscard]] static Result<std::unique_ptr<WriterEndpoint>> Create(Participant& participant,
                                                                      eprosima::fastdds::dds::Topic* topic,
                                                                      const topics::QosSpec& qos);
  /// Detaches the listener before the writer goes, so no match callback runs into it.
  ~WriterEndpoint();
  WriterEndpoint(const WriterEndpoint&) = delete;
  WriterEndpoint& operator=(const WriterEndpoint&) = delete;

  /// Publishes one sample of the topic's type; false when Fast DDS refused it (e.g.
  /// history full).
  bool Write(const void* sample) {
    return writer_->write(const_cast<void*>(sample));  // Fast DDS 2.x takes void*
  }

  [[nodiscard]] int MatchedReaders() const { return listener_.matched.load(); }

  /// Reliable topics: waits until every matched reliable reader acknowledged every
  /// sample written so far (a writer deleted earlier takes unacknowledged samples with
  /// it: the last ones a recorder was still to receive); false on timeout. Best effort:
  /// returns true at once.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) const;

  /// Waits until at least `count` readers matched; false on timeout.
  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const;

  [[nodiscard]] eprosima::fastdds::dds::DataWriter* native() const { return writer_; }

 private:
  explicit WriterEndpoint(Participant& participant) : participant_(participant) {}

  struct Listener : eprosima::fastdds::dds::DataWriterListener {
    void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                                const eprosima::fastdds::dds::PublicationMatchedStatus& s) override;
    std::string topic_name;  // set before the writer exists, read-only afterwards
    std::atomic<int> matched{0};
  };

  Participant& participant_;
  Listener listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

/// A DataReader on `topic` with the QoS of a row of the topic table (ReaderQos(qos)) and
/// `listener`, or nullptr when Fast DDS refuses it. Out of line for the reason given at
/// WriterEndpoint::Create.
[[nodiscard]] eprosima::fastdds::dds::DataReader* CreateDataReader(
    Participant& participant, eprosima::fastdds::dds::Topic* topic, const topics::QosSpec& qos,
    eprosima::fastdds::dds::DataReaderListener* listener);

template <class PubSubT>
class Writer {
 public:
  using Data = typename PubSubT::type;

  /// The writer with the topic's own QoS (WriterQos(spec.qos)), or kInternal naming the
  /// topic when Fast DDS refuses it.
  [[nodiscard]] static Result<std::unique_ptr<Writer>> Create(Participant& participant,
                                                              const topics::TopicSpec& spec) {
    ROVER_ASSIGN_OR_RETURN(auto* topic, TopicOf(participant, spec));
    ROVER_ASSIGN_OR_RETURN(auto endpoint, WriterEndpoint::Create(participant, topic, spec.qos));
    return Result<std::unique_ptr<Writer>>(std::unique_ptr<Writer>(new Writer(std::move(endpoint))));
  }

  /// The spec's topic and type with QoS of the caller's own (a test that needs a
  /// history or heartbeat the contract does not give the topic).
  [[nodiscard]] static Result<std::unique_ptr<Writer>> Create(
      Participant& participant, const topics::TopicSpec& spec,
      const eprosima::fastdds::dds::DataWriterQos& qos) {
    ROVER_ASSIGN_OR_RETURN(auto* topic, TopicOf(participant, spec));
    ROVER_ASSIGN_OR_RETURN(auto endpoint, WriterEndpoint::Create(participant, topic, qos));
    return Result<std::unique_ptr<Writer>>(std::unique_ptr<Writer>(new Writer(std::move(endpoint))));
  }

  /// Publishes one sample; false when Fast DDS refused it (e.g. history full).
  bool Write(const Data& sample) { return endpoint_->Write(&sample); }

  [[nodiscard]] int MatchedReaders() const { return endpoint_->MatchedReaders(); }

  /// See WriterEndpoint::WaitForAcknowledgments.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) const {
    return endpoint_->WaitForAcknowledgments(timeout);
  }

  /// Waits until at least `count` readers matched; false on timeout.
  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const {
    return endpoint_->WaitForReaders(count, timeout);
  }

  [[nodiscard]] eprosima::fastdds::dds::DataWriter* native() const { return endpoint_->native(); }

 private:
  explicit Writer(std::unique_ptr<WriterEndpoint> endpoint) : endpoint_(std::move(endpoint)) {}

  static Result<eprosima::fastdds::dds::Topic*> TopicOf(Participant& participant,
                                                        const topics::TopicSpec& spec) {
    auto* topic = participant.GetTopic(std::string(spec.name), new PubSubT());
    if (topic == nullptr)
      return Status(StatusCode::kInternal, "cannot create topic " + std::string(spec.name));
    return topic;
  }

  std::unique_ptr<WriterEndpoint> endpoint_;
};

template <class PubSubT>
class Reader {
 public:
  using Data = typename PubSubT::type;
  using Callback = std::function<void(const Data&, const SampleMeta&)>;

  /// The reader, or kInternal naming the topic when Fast DDS refuses it.
  [[nodiscard]] static Result<std::unique_ptr<Reader>> Create(Participant& participant,
                                                              const topics::TopicSpec& spec,
                                                              Callback on_sample) {
    auto* topic = participant.GetTopic(std::string(spec.name), new PubSubT());
    if (topic == nullptr)
      return Status(StatusCode::kInternal, "cannot create topic " + std::string(spec.name));
    std::unique_ptr<Reader> self(new Reader(participant, std::move(on_sample)));
    self->topic_name_ = std::string(spec.name);
    self->reader_ = CreateDataReader(participant, topic, spec.qos, &self->listener_);
    if (self->reader_ == nullptr) {
      return Status(StatusCode::kInternal, "cannot create a reader on " + std::string(spec.name));
    }
    return Result<std::unique_ptr<Reader>>(std::move(self));
  }

  ~Reader() {
    if (reader_ != nullptr) {
      // Detach the listener first so no callback runs while we tear down.
      reader_->set_listener(nullptr);
      participant_.subscriber()->delete_datareader(reader_);
    }
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  [[nodiscard]] int MatchedWriters() const { return listener_.matched.load(); }
  [[nodiscard]] uint64_t SamplesReceived() const { return listener_.received.load(); }
  [[nodiscard]] uint64_t CallbackErrors() const { return listener_.errors.load(); }

  bool WaitForWriters(int count, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (MatchedWriters() < count) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
  }

 private:
  Reader(Participant& participant, Callback on_sample)
      : participant_(participant), listener_(this, std::move(on_sample)) {}

  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    Listener(Reader* owner, Callback cb) : self(owner), on_sample(std::move(cb)) {}

    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      eprosima::fastdds::dds::SampleInfo info;
      // `scratch` is reused across samples so steady-state takes do not allocate
      // (beyond what the type's strings/sequences need).
      while (reader->take_next_sample(&scratch, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        received.fetch_add(1);
        SampleMeta meta{ToNs(info.source_timestamp), ToNs(info.reception_timestamp)};
        try {
          on_sample(scratch, meta);
        } catch (const std::exception& e) {
          errors.fetch_add(1);
          ROVER_LOG_ERROR("{}: sample handler failed: {}", self->topic_name_, e.what());
        } catch (...) {
          errors.fetch_add(1);
          ROVER_LOG_ERROR("{}: sample handler failed with a non-standard exception", self->topic_name_);
        }
      }
    }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
      matched.store(s.current_count);
      ROVER_LOG_DEBUG("reader {}: {} a writer, {} matched now", self->topic_name_,
                      s.current_count_change > 0 ? "matched" : "lost", s.current_count);
    }

    Reader* self;
    Callback on_sample;
    Data scratch;
    std::atomic<int> matched{0};
    std::atomic<uint64_t> received{0};
    std::atomic<uint64_t> errors{0};
  };

  Participant& participant_;
  Listener listener_;
  std::string topic_name_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace rover::dds

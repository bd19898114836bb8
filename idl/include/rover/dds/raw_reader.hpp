#pragma once
// A reader of serialized payloads: each sample arrives as the CDR payload exactly as
// it was on the wire (dds::RawSample, encapsulation header included), under any DDS
// type name through RawType, so a process can take a type it was not compiled with.
// The bridge's recorder subscribes to every discovered topic with it.
//
//   ROVER_ASSIGN_OR_RETURN(auto reader, dds::RawReader::Create(participant, "rt/x", "pkg::X", false, qos,
//       [&](RawSample& sample, const RawSampleInfo& info) {...}));
//
// Callbacks run on Fast DDS's listener thread and must return at once. No exception
// ever escapes into Fast DDS: a throwing callback is logged, the sample is dropped.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/dds/participant.hpp"
#include "rover/dds/raw_type.hpp"

namespace rover::dds {

/// What a raw reader knows about a sample besides its bytes.
struct RawSampleInfo {
  SampleMeta meta;                                      ///< source and reception timestamps
  eprosima::fastrtps::rtps::InstanceHandle_t instance;  ///< the sample's instance (keyed topics)
};

/// Whether a sample the reader rejected at its resource limits is lost. A reliable
/// reader leaves a sample it refused for want of room (samples or samples-per-instance
/// limit) unacknowledged, so the writer sends it again; should the writer drop it
/// first, the sample-lost status counts it. A best-effort reader gets no second copy,
/// and a sample refused at the instances limit is never taken by any reader.
[[nodiscard]] bool RejectionLosesTheSample(eprosima::fastdds::dds::ReliabilityQosPolicyKind reliability,
                                           eprosima::fastdds::dds::SampleRejectedStatusKind reason);

class RawReader {
 public:
  /// One valid sample. The callback may take the bytes (std::move(sample.bytes)).
  using SampleCallback = std::function<void(RawSample& sample, const RawSampleInfo& info)>;
  /// The number of writers matched to the reader changed (0: the last one left).
  using MatchedCallback = std::function<void(int writers)>;
  /// DDS reported `count` more samples lost on the way (sample-lost status) or refused
  /// for good at the reader's resource limits (sample-rejected status, where
  /// RejectionLosesTheSample says so).
  using LostCallback = std::function<void(int count)>;

  /// The reader on `topic_name` with type `type_name` (as discovered, no leading "::")
  /// and key kind `keyed` (a writer of the other kind never matches), or kInternal:
  /// "<topic>: cannot create the topic with type <type>" or "cannot create a reader on
  /// <topic>". Callbacks may come before Create returns. `on_matched` and `on_lost` may
  /// be empty.
  [[nodiscard]] static Result<std::unique_ptr<RawReader>> Create(
      Participant& participant, const std::string& topic_name, const std::string& type_name, bool keyed,
      const eprosima::fastdds::dds::DataReaderQos& qos, SampleCallback on_sample,
      MatchedCallback on_matched = {}, LostCallback on_lost = {});
  /// Detaches the listener before the reader goes, so no callback runs into it.
  ~RawReader();
  RawReader(const RawReader&) = delete;
  RawReader& operator=(const RawReader&) = delete;

  [[nodiscard]] int MatchedWriters() const { return listener_.matched.load(); }
  [[nodiscard]] eprosima::fastdds::dds::DataReader* native() const { return reader_; }

 private:
  RawReader(Participant& participant, std::string topic_name, SampleCallback on_sample,
            MatchedCallback on_matched, LostCallback on_lost);

  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
    void on_subscription_matched(eprosima::fastdds::dds::DataReader* reader,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override;
    void on_sample_lost(eprosima::fastdds::dds::DataReader* reader,
                        const eprosima::fastdds::dds::SampleLostStatus& s) override;
    void on_sample_rejected(eprosima::fastdds::dds::DataReader* reader,
                            const eprosima::fastrtps::SampleRejectedStatus& s) override;
    std::string topic_name;  // set before the reader exists, read-only afterwards
    SampleCallback on_sample;
    MatchedCallback on_matched;
    LostCallback on_lost;
    std::atomic<int> matched{0};
  };

  Participant& participant_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace rover::dds

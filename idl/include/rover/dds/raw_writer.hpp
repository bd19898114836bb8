#pragma once
// A writer of serialized payloads: each sample is a CDR payload exactly as it goes on
// the wire (dds::RawSample, encapsulation header included), published under any DDS
// type name through RawType, so a process can publish a type it was not compiled
// with. The bridge's player replays recorded channels with it; tests publish types
// the contract does not define.
//
//   ROVER_ASSIGN_OR_RETURN(auto writer, dds::RawWriter::Create(participant, "rt/x", "pkg::X", false, qos));
//   writer->Write(sample);
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include <chrono>
#include <memory>
#include <string>

#include "rover/common/status.hpp"
#include "rover/dds/endpoint.hpp"
#include "rover/dds/participant.hpp"
#include "rover/dds/raw_type.hpp"

namespace rover::dds {

class RawWriter {
 public:
  /// The writer on `topic_name` with type `type_name` (as discovered or recorded, no
  /// leading "::") and key kind `keyed` (a reader of the other kind never matches), or
  /// kInternal: "<topic>: cannot create the topic with type <type>" or "cannot create a
  /// writer on <topic>".
  [[nodiscard]] static Result<std::unique_ptr<RawWriter>> Create(
      Participant& participant, const std::string& topic_name, const std::string& type_name, bool keyed,
      const eprosima::fastdds::dds::DataWriterQos& qos);

  /// Publishes one payload; false when Fast DDS refused it (a payload shorter than its
  /// 4-byte header, a full history past max_blocking_time).
  bool Write(const RawSample& sample) { return endpoint_->Write(&sample); }

  [[nodiscard]] int MatchedReaders() const { return endpoint_->MatchedReaders(); }
  /// See WriterEndpoint::WaitForAcknowledgments.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) const {
    return endpoint_->WaitForAcknowledgments(timeout);
  }
  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const {
    return endpoint_->WaitForReaders(count, timeout);
  }

  /// Keyed topics: true when instance keys come from the contract's generated type
  /// (exact), false when they are a hash of the payload (RawType::getKey).
  [[nodiscard]] bool exact_keys() const { return exact_keys_; }

 private:
  RawWriter(std::unique_ptr<WriterEndpoint> endpoint, bool exact_keys)
      : endpoint_(std::move(endpoint)), exact_keys_(exact_keys) {}

  std::unique_ptr<WriterEndpoint> endpoint_;
  bool exact_keys_ = false;
};

}  // namespace rover::dds

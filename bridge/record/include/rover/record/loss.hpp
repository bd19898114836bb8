#pragma once
// What a recording lost between DDS and its file, per topic (docs/MCAP.md "Loss
// accounting"): samples DDS reported lost or rejected to the recorder's reader, samples
// dropped at its full queue or from its snapshot memory, and the gaps a file's own
// messages show in their `seq`, for the types whose seq counts +1 per sample and
// instance. Pure: no DDS.
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rover/mcap/records.hpp"

namespace rover::record {

/// The seq of one CDR sample (encapsulation header included) of a type whose seq is
/// +1 per sample and instance and which starts with `@key string vehicle_id; int64
/// stamp_ns; uint64 seq` (VehicleState, WheelCommand, SensorFrame, Diagnostics);
/// nullopt for any other type or a sample too short to hold it.
[[nodiscard]] std::optional<std::uint64_t> CountingSeq(std::string_view type_name, const std::byte* data,
                                                       std::size_t size);

/// Whether the type is one of those (checked once per topic, not per sample).
[[nodiscard]] bool HasCountingSeq(std::string_view type_name);
/// The seq of a sample of such a type (the type not checked again).
[[nodiscard]] std::optional<std::uint64_t> SeqAfterKey(const std::byte* data, std::size_t size);

/// Seq gaps per topic index over the samples one file holds, per instance. A seq that
/// goes back (a writer restarted) starts the count again without a gap.
class SeqGaps {
 public:
  /// Returns the gap this seq shows (0: none).
  std::uint64_t Observe(std::uint32_t topic_index, const std::array<std::uint8_t, 16>& instance,
                        std::uint64_t seq);
  [[nodiscard]] std::uint64_t Gaps(std::uint32_t topic_index) const;

 private:
  std::map<std::pair<std::uint32_t, std::array<std::uint8_t, 16>>, std::uint64_t> last_seq_;
  std::vector<std::uint64_t> gaps_;
};

/// One topic's losses.
struct TopicLoss {
  std::uint64_t dds_lost = 0;          ///< DDS sample-lost and sample-rejected counts of the reader
  std::uint64_t queue_dropped = 0;     ///< at the full DDS -> writer queue
  std::uint64_t snapshot_dropped = 0;  ///< from the snapshot memory at its byte bound
  std::uint64_t seq_gaps = 0;          ///< seq values missing between the file's messages

  [[nodiscard]] std::uint64_t Total() const { return dds_lost + queue_dropped + snapshot_dropped + seq_gaps; }
  TopicLoss& operator-=(const TopicLoss& earlier);
};

/// The name of the metadata record every recorded file ends with.
inline constexpr std::string_view kLossMetadataName = "roverlink.loss";

/// The loss record: one key per topic, "dds_lost=0 queue_dropped=2 snapshot_dropped=0
/// seq_gaps=2".
[[nodiscard]] mcap::Metadata LossMetadata(const std::vector<std::pair<std::string, TopicLoss>>& topics);
/// The losses a file's record states, by topic; topics whose value does not parse are
/// left out.
[[nodiscard]] std::map<std::string, TopicLoss> ParseLossMetadata(const mcap::Metadata& metadata);

}  // namespace rover::record

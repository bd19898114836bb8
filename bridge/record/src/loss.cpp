#include "rover/record/loss.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace rover::record {

namespace {

constexpr std::string_view kCountingTypes[] = {"rover::msg::VehicleState", "rover::msg::WheelCommand",
                                               "rover::msg::SensorFrame", "rover::msg::Diagnostics"};

std::uint64_t Load(const std::byte* p, std::size_t n, bool little_endian) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto byte = std::to_integer<std::uint64_t>(p[little_endian ? i : n - 1 - i]);
    v |= byte << (8 * i);
  }
  return v;
}

}  // namespace

bool HasCountingSeq(std::string_view type_name) {
  return std::find(std::begin(kCountingTypes), std::end(kCountingTypes), type_name) !=
         std::end(kCountingTypes);
}

std::optional<std::uint64_t> CountingSeq(std::string_view type_name, const std::byte* data,
                                         std::size_t size) {
  return HasCountingSeq(type_name) ? SeqAfterKey(data, size) : std::nullopt;
}

std::optional<std::uint64_t> SeqAfterKey(const std::byte* data, std::size_t size) {
  // Plain CDR (XCDR1): a 4-byte encapsulation header, then the body, aligned from the
  // body's start: the string's uint32 length (its characters and NUL follow), the
  // int64 stamp at the next multiple of 8, the uint64 seq after it.
  constexpr std::size_t kHeader = 4;
  if (size < kHeader + 4 || std::to_integer<int>(data[0]) != 0 || std::to_integer<int>(data[1]) > 1) {
    return std::nullopt;
  }
  const bool little_endian = std::to_integer<int>(data[1]) == 1;
  const std::byte* body = data + kHeader;
  const std::size_t body_size = size - kHeader;
  const std::uint64_t length = Load(body, 4, little_endian);
  std::size_t at = 4 + static_cast<std::size_t>(std::min<std::uint64_t>(length, body_size));
  at = (at + 7) / 8 * 8 + 8;  // past the stamp
  if (at + 8 > body_size) return std::nullopt;
  return Load(body + at, 8, little_endian);
}

std::uint64_t SeqGaps::Observe(std::uint32_t topic_index, const std::array<std::uint8_t, 16>& instance,
                               std::uint64_t seq) {
  if (gaps_.size() <= topic_index) gaps_.resize(topic_index + 1, 0);
  const auto [it, first] = last_seq_.try_emplace({topic_index, instance}, seq);
  if (first) return 0;
  const std::uint64_t gap = seq > it->second + 1 ? seq - it->second - 1 : 0;
  gaps_[topic_index] += gap;
  it->second = seq;
  return gap;
}

std::uint64_t SeqGaps::Gaps(std::uint32_t topic_index) const {
  return topic_index < gaps_.size() ? gaps_[topic_index] : 0;
}

TopicLoss& TopicLoss::operator-=(const TopicLoss& earlier) {
  const auto minus = [](std::uint64_t a, std::uint64_t b) { return a > b ? a - b : 0; };
  dds_lost = minus(dds_lost, earlier.dds_lost);
  queue_dropped = minus(queue_dropped, earlier.queue_dropped);
  snapshot_dropped = minus(snapshot_dropped, earlier.snapshot_dropped);
  seq_gaps = minus(seq_gaps, earlier.seq_gaps);
  return *this;
}

mcap::Metadata LossMetadata(const std::vector<std::pair<std::string, TopicLoss>>& topics) {
  mcap::Metadata m;
  m.name = std::string(kLossMetadataName);
  for (const auto& [topic, loss] : topics) {
    char value[160];
    std::snprintf(
        value, sizeof(value), "dds_lost=%llu queue_dropped=%llu snapshot_dropped=%llu seq_gaps=%llu",
        static_cast<unsigned long long>(loss.dds_lost), static_cast<unsigned long long>(loss.queue_dropped),
        static_cast<unsigned long long>(loss.snapshot_dropped),
        static_cast<unsigned long long>(loss.seq_gaps));
    m.metadata[topic] = value;
  }
  return m;
}

std::map<std::string, TopicLoss> ParseLossMetadata(const mcap::Metadata& metadata) {
  std::map<std::string, TopicLoss> out;
  for (const auto& [topic, value] : metadata.metadata) {
    unsigned long long dds = 0, queue = 0, snapshot = 0, gaps = 0;
    if (std::sscanf(value.c_str(), "dds_lost=%llu queue_dropped=%llu snapshot_dropped=%llu seq_gaps=%llu",
                    &dds, &queue, &snapshot, &gaps) != 4) {
      continue;
    }
    out[topic] = TopicLoss{dds, queue, snapshot, gaps};
  }
  return out;
}

}  // namespace rover::record

#pragma once
// The recorder's snapshot memory: the last `window` of every recorded topic, bounded in
// bytes, from which a snapshot file is cut when a trigger fires (recorder.hpp,
// docs/MCAP.md "Snapshot mode"). Pure: no DDS, no clock (time is the messages' log
// time), one thread.
//
// Payloads are copied into one byte ring allocated at its bound, entries into a ring
// that only grows until it holds the window: once warm, Push allocates nothing. When
// the bytes do not fit, the oldest messages go first; those still inside the window
// are counted as dropped, per topic (the snapshot will miss them). A transient-local
// (latched) sample leaving the ring is kept aside as its instance's state, so that a
// snapshot can begin with every latched topic however old its last sample is.
//
//   SnapshotBuffer buffer(10'000'000'000, 256 << 20);
//   buffer.Push(message, /*latched=*/false);
//   buffer.ForEachFrom(t0, [](const BufferedMessage& m) { ... });
//   for (const BufferedMessage& m : buffer.LatchedAt(t0)) { ... }
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace rover::record {

/// A sample's instance (the DDS instance handle's 16 bytes; zeros for unkeyed topics).
using InstanceKey = std::array<std::uint8_t, 16>;

/// One message as the buffer hands it out; `data` points into the buffer and is valid
/// until the next Push.
struct BufferedMessage {
  std::uint32_t topic_index = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  InstanceKey instance{};
  const std::byte* data = nullptr;
  std::size_t size = 0;
};

class SnapshotBuffer {
 public:
  /// Keeps messages whose log time is within `window_ns` of the newest, in at most
  /// `max_bytes` of payload (the ring is allocated once, untouched until used).
  SnapshotBuffer(std::uint64_t window_ns, std::uint64_t max_bytes);

  /// Copies the message in, evicting what falls out of the window or does not fit.
  /// A message larger than the whole bound is not kept (counted as dropped).
  void Push(const BufferedMessage& message, bool latched);

  /// Every buffered message with log time >= from_ns, oldest first.
  void ForEachFrom(std::uint64_t from_ns, const std::function<void(const BufferedMessage&)>& visit) const;

  /// The state of every latched (topic, instance) at time t_ns: its newest message with
  /// log time < t_ns, from the ring or kept aside, ordered by log time. Exact for any
  /// t_ns from the oldest buffered message on; before it, the newest sample that left
  /// the ring stands in (only that one is kept aside).
  [[nodiscard]] std::vector<BufferedMessage> LatchedAt(std::uint64_t t_ns) const;

  /// Messages evicted while still inside the window, by topic index (0 beyond the vector).
  [[nodiscard]] const std::vector<std::uint64_t>& dropped() const { return dropped_; }
  [[nodiscard]] std::uint64_t dropped_total() const { return dropped_total_; }
  [[nodiscard]] std::size_t messages() const { return count_; }
  [[nodiscard]] std::uint64_t bytes() const { return used_bytes_; }
  /// Log time of the oldest buffered message (0 when empty).
  [[nodiscard]] std::uint64_t oldest_log_time_ns() const;
  [[nodiscard]] std::uint64_t window_ns() const { return window_ns_; }
  [[nodiscard]] std::uint64_t max_bytes() const { return capacity_; }

 private:
  struct Entry {
    BufferedMessage message;  // data is rebuilt from offset when handed out
    std::uint64_t offset = 0;
    bool latched = false;
  };
  struct KeptLatched {
    BufferedMessage message;
    std::vector<std::byte> bytes;
  };

  const Entry& At(std::size_t i) const { return entries_[(head_ + i) % entries_.size()]; }
  BufferedMessage View(const Entry& e) const;
  void EvictOldest(bool counts_as_drop);
  // A payload takes at least one byte, so that the ring's occupied span is never empty
  // while it holds an entry.
  static std::uint64_t Footprint(std::size_t size) { return size > 0 ? size : 1; }
  bool Fits(std::size_t size, std::uint64_t* offset) const;
  void GrowEntries();

  std::uint64_t window_ns_;
  std::uint64_t capacity_;
  std::unique_ptr<std::byte[]> ring_;
  std::uint64_t write_offset_ = 0;  // where the next payload goes
  std::uint64_t used_bytes_ = 0;    // payload bytes buffered
  std::vector<Entry> entries_;      // ring of entries_.size() slots
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint64_t newest_log_time_ns_ = 0;
  std::map<std::pair<std::uint32_t, InstanceKey>, KeptLatched> kept_latched_;
  std::vector<std::uint64_t> dropped_;
  std::uint64_t dropped_total_ = 0;
};

}  // namespace rover::record

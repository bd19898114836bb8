#include "rover/record/snapshot_buffer.hpp"

#include <algorithm>
#include <cstring>

namespace rover::record {

SnapshotBuffer::SnapshotBuffer(std::uint64_t window_ns, std::uint64_t max_bytes)
    : window_ns_(window_ns),
      capacity_(max_bytes),
      // Default-initialised: the pages are the kernel's until a payload is written there,
      // so the resident size grows with what is buffered, up to the bound.
      ring_(new std::byte[max_bytes]) {}

BufferedMessage SnapshotBuffer::View(const Entry& e) const {
  BufferedMessage m = e.message;
  m.data = ring_.get() + e.offset;
  return m;
}

std::uint64_t SnapshotBuffer::oldest_log_time_ns() const {
  return count_ > 0 ? At(0).message.log_time_ns : 0;
}

// The occupied span runs from the oldest entry's payload (the tail) to write_offset_,
// wrapping at the end of the ring: wrapped exactly when write_offset_ <= tail.
bool SnapshotBuffer::Fits(std::size_t size, std::uint64_t* offset) const {
  if (count_ == 0) {
    *offset = 0;
    return size <= capacity_;
  }
  const std::uint64_t tail = At(0).offset;
  if (write_offset_ > tail) {
    if (capacity_ - write_offset_ >= size) {
      *offset = write_offset_;
      return true;
    }
    // Wrap to the start; the rest of the end stays unused until the tail passes it.
    *offset = 0;
    return tail >= size;
  }
  *offset = write_offset_;
  return tail - write_offset_ >= size;
}

void SnapshotBuffer::GrowEntries() {
  std::vector<Entry> grown(std::max<std::size_t>(64, entries_.size() * 2));
  for (std::size_t i = 0; i < count_; ++i) grown[i] = At(i);
  entries_.swap(grown);
  head_ = 0;
}

void SnapshotBuffer::EvictOldest(bool counts_as_drop) {
  const Entry& e = At(0);
  if (e.latched) {
    KeptLatched& kept = kept_latched_[{e.message.topic_index, e.message.instance}];
    kept.bytes.assign(ring_.get() + e.offset, ring_.get() + e.offset + e.message.size);
    kept.message = e.message;
  }
  if (counts_as_drop) {
    ++dropped_[e.message.topic_index];
    ++dropped_total_;
  }
  used_bytes_ -= e.message.size;
  head_ = (head_ + 1) % entries_.size();
  if (--count_ == 0) write_offset_ = 0;
}

void SnapshotBuffer::Push(const BufferedMessage& message, bool latched) {
  if (dropped_.size() <= message.topic_index) dropped_.resize(message.topic_index + 1, 0);
  newest_log_time_ns_ = std::max(newest_log_time_ns_, message.log_time_ns);
  while (count_ > 0 && At(0).message.log_time_ns + window_ns_ < newest_log_time_ns_) EvictOldest(false);
  const std::uint64_t footprint = Footprint(message.size);
  if (footprint > capacity_) {
    ++dropped_[message.topic_index];
    ++dropped_total_;
    return;
  }
  // What the window still holds but the bytes cannot: the oldest go, counted.
  std::uint64_t offset = 0;
  while (!Fits(footprint, &offset)) EvictOldest(true);
  if (count_ == entries_.size()) GrowEntries();
  if (message.size > 0) std::memcpy(ring_.get() + offset, message.data, message.size);
  Entry& e = entries_[(head_ + count_) % entries_.size()];
  e.message = message;
  e.message.data = nullptr;
  e.offset = offset;
  e.latched = latched;
  ++count_;
  write_offset_ = offset + footprint;
  used_bytes_ += message.size;
}

void SnapshotBuffer::ForEachFrom(std::uint64_t from_ns,
                                 const std::function<void(const BufferedMessage&)>& visit) const {
  for (std::size_t i = 0; i < count_; ++i) {
    const Entry& e = At(i);
    if (e.message.log_time_ns >= from_ns) visit(View(e));
  }
}

std::vector<BufferedMessage> SnapshotBuffer::LatchedAt(std::uint64_t t_ns) const {
  std::map<std::pair<std::uint32_t, InstanceKey>, BufferedMessage> state;
  // Kept-aside samples left the ring, so they are older than anything in it: the state
  // before t_ns whenever the ring covers t_ns, and the best known one when it does not
  // (the byte bound evicted past t_ns).
  for (const auto& [key, kept] : kept_latched_) {
    BufferedMessage m = kept.message;
    m.data = kept.bytes.data();
    state[key] = m;
  }
  for (std::size_t i = 0; i < count_; ++i) {
    const Entry& e = At(i);
    if (e.latched && e.message.log_time_ns < t_ns)
      state[{e.message.topic_index, e.message.instance}] = View(e);
  }
  std::vector<BufferedMessage> out;
  out.reserve(state.size());
  for (const auto& [key, m] : state) out.push_back(m);
  std::stable_sort(out.begin(), out.end(), [](const BufferedMessage& a, const BufferedMessage& b) {
    return a.log_time_ns < b.log_time_ns;
  });
  return out;
}

}  // namespace rover::record

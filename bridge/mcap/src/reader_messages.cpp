// ReadMessages: which blocks a read needs and in what order, and the merge of their
// messages by log time.
#include "rover/mcap/reader.hpp"

#include <algorithm>
#include <memory>

#include "reader_internal.hpp"
#include "wire.hpp"

namespace rover::mcap {

// One ReadMessages call: the blocks it needs in read order, what each channel id
// resolves to, and the loaded blocks (runs) whose messages it merges by log time. The
// per-message path (Deliver*, Emit) stays in this file so it inlines into one loop.
class Reader::MessageMerge {
 public:
  MessageMerge(Reader& reader, const ReadMessagesOptions& options, const MessageCallback& callback,
               ReadMessagesStats& stats)
      : r_(reader),
        options_(options),
        callback_(callback),
        st_(stats),
        by_time_(options.order == ReadOrder::kLogTime) {}

  Status Read();

 private:
  // Per channel id: what a message on it resolves to (refreshed when a chunk adds one).
  struct Route {
    const Channel* channel = nullptr;
    const Schema* schema = nullptr;
    bool wanted = false;
  };
  // One loaded block: its records and its wanted messages, sorted by log time.
  struct Entry {
    Timestamp log_time;
    std::uint64_t pos;  // record content start within the records
    std::uint64_t size;
  };
  struct Run {
    BlockBuffer buffer;
    const std::uint8_t* records = nullptr;
    std::vector<Entry> entries;
    std::size_t next = 0;
    std::uint64_t offset = 0;  // the block's file offset: tie-break among equal log times
  };

  bool HoldsWanted(const Block& b) const;
  void OrderBlocks();
  void RouteChannel(std::uint16_t id);
  Status LoadDueBlocks();
  std::unique_ptr<Run> Load(const Block& b, Status& status);
  Status IndexRecords(Run& run, std::uint64_t size, std::uint64_t block_offset);
  void DeliverSingle();
  void DeliverEarliest();
  inline void Emit(const Run& run, const Entry& e);
  void RetireFinished();

  Reader& r_;
  const ReadMessagesOptions& options_;
  const MessageCallback& callback_;
  ReadMessagesStats& st_;
  const bool by_time_;
  std::vector<std::size_t> order_;  // indexes into blocks_, in read order
  std::size_t next_ = 0;            // the next of order_ to load
  std::vector<Route> routes_;
  std::vector<std::unique_ptr<Run>> pool_;  // finished runs, reused (buffers keep their capacity)
  std::vector<std::unique_ptr<Run>> active_;
  bool stop_ = false;
};

Status Reader::ReadMessages(const ReadMessagesOptions& options, const MessageCallback& callback,
                            ReadMessagesStats* stats) {
  if (input_ == nullptr)
    return Status(StatusCode::kInvalidArgument, "ReadMessages before a successful Open()");
  ReadMessagesStats local;
  ReadMessagesStats& st = stats != nullptr ? *stats : local;
  st = ReadMessagesStats{};
  return MessageMerge(*this, options, callback, st).Read();
}

Status Reader::MessageMerge::Read() {
  OrderBlocks();
  for (const auto& [id, channel] : r_.channels_) RouteChannel(id);
  while (!stop_) {
    if (Status s = LoadDueBlocks(); !s.ok()) return s;
    if (active_.empty()) break;
    if (active_.size() == 1) {
      DeliverSingle();
    } else {
      DeliverEarliest();
    }
    RetireFinished();
  }
  return Status::Ok();
}

// With a topic filter, a chunk whose message indexes name only known, unwanted
// channels is not read at all (an indexed read); one naming none, or a channel not
// yet known (defined inside a chunk), is.
bool Reader::MessageMerge::HoldsWanted(const Block& b) const {
  if (options_.topics.empty() || b.chunk_index < 0) return true;
  const auto& offsets = r_.chunk_indexes_[static_cast<std::size_t>(b.chunk_index)].message_index_offsets;
  if (offsets.empty()) return true;
  for (const auto& [id, offset] : offsets) {
    const auto it = r_.channels_.find(id);
    if (it == r_.channels_.end() || options_.topics.count(it->second.topic) > 0) return true;
  }
  return false;
}

// The blocks that may hold wanted messages, by start time (time order) or offset.
void Reader::MessageMerge::OrderBlocks() {
  const std::vector<Block>& blocks = r_.blocks_;
  order_.reserve(blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const Block& b = blocks[i];
    if (b.end_time >= options_.start_time && b.start_time <= options_.end_time && HoldsWanted(b))
      order_.push_back(i);
  }
  const bool by_time = by_time_;
  std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
    const Block& x = blocks[a];
    const Block& y = blocks[b];
    if (by_time && x.start_time != y.start_time) return x.start_time < y.start_time;
    return x.offset < y.offset;
  });
}

void Reader::MessageMerge::RouteChannel(std::uint16_t id) {
  if (routes_.size() <= id) routes_.resize(std::size_t{id} + 1);
  Route& r = routes_[id];
  const auto it = r_.channels_.find(id);
  if (it == r_.channels_.end()) return;
  r.channel = &it->second;
  const auto schema = r_.schemas_.find(it->second.schema_id);
  r.schema = schema != r_.schemas_.end() ? &schema->second : nullptr;
  r.wanted = options_.topics.empty() || options_.topics.count(it->second.topic) > 0;
}

// Loads every block that may hold a message at or before the earliest pending one.
Status Reader::MessageMerge::LoadDueBlocks() {
  while (next_ < order_.size()) {
    const Block& b = r_.blocks_[order_[next_]];
    if (!active_.empty()) {
      if (!by_time_) break;
      Timestamp head = ~Timestamp{0};
      for (const auto& run : active_) head = std::min(head, run->entries[run->next].log_time);
      if (b.start_time > head) break;
    }
    ++next_;
    Status s;
    auto run = Load(b, s);
    if (!s.ok()) {
      if (!options_.skip_corrupt_chunks) return s;
      ++st_.chunks_skipped;
      st_.errors.push_back(s.ToString());
      continue;
    }
    ++st_.chunks_read;
    if (run != nullptr) active_.push_back(std::move(run));
  }
  return Status::Ok();
}

// Loads a block into a run (nullptr and a status on failure; an empty run is returned
// to the pool and yields nullptr with an ok status).
std::unique_ptr<Reader::MessageMerge::Run> Reader::MessageMerge::Load(const Block& b, Status& status) {
  std::unique_ptr<Run> run;
  if (pool_.empty()) {
    run = std::make_unique<Run>();
  } else {
    run = std::move(pool_.back());
    pool_.pop_back();
  }
  run->entries.clear();
  run->next = 0;
  run->offset = b.offset;
  std::uint64_t size = 0;
  status = r_.LoadBlock(b, run->buffer, run->records, size);
  if (status.ok()) status = IndexRecords(*run, size, b.offset);
  if (!status.ok() || run->entries.empty()) {
    pool_.push_back(std::move(run));
    return nullptr;
  }
  return run;
}

// Lists the run's wanted messages (sorted by log time for a time-ordered read) and
// takes in the schemas and channels its records define.
Status Reader::MessageMerge::IndexRecords(Run& run, std::uint64_t size, std::uint64_t block_offset) {
  const std::uint8_t* base = run.records;
  std::uint64_t p = 0;
  bool sorted = true;
  Timestamp last = 0;
  while (p < size) {
    if (size - p < wire::kRecordPrefixBytes) {
      return Status(StatusCode::kMalformed, "record" + At(block_offset) + " block overruns its end");
    }
    const std::uint8_t op = base[p];
    const std::uint64_t len = wire::LoadU64(base + p + 1);
    p += wire::kRecordPrefixBytes;
    if (len > size - p) {
      return Status(StatusCode::kMalformed, "record inside the block" + At(block_offset) + " overruns it");
    }
    if (op == kMessageOp) {
      if (len < wire::kMessagePrefixBytes) {
        return Status(StatusCode::kMalformed, "message record too short" + At(block_offset));
      }
      const std::uint16_t channel_id = wire::LoadU16(base + p);
      const Timestamp log_time = wire::LoadU64(base + p + 6);
      if (channel_id >= routes_.size() || routes_[channel_id].channel == nullptr) {
        ++st_.unknown_channel_messages;
      } else if (routes_[channel_id].wanted && log_time >= options_.start_time &&
                 log_time <= options_.end_time) {
        if (log_time < last) sorted = false;
        last = log_time;
        run.entries.push_back({log_time, p, len});
      }
    } else if (op == kSchemaOp || op == kChannelOp) {
      const std::size_t schemas_before = r_.schemas_.size();
      const std::uint16_t added = r_.AddSchemaOrChannel(op, base + p, len);
      if (added != 0) RouteChannel(added);
      if (r_.schemas_.size() != schemas_before) {
        for (const auto& [id, channel] : r_.channels_) RouteChannel(id);  // a channel may have waited for it
      }
    }
    p += len;
  }
  if (by_time_ && !sorted) {
    std::stable_sort(run.entries.begin(), run.entries.end(),
                     [](const Entry& a, const Entry& x) { return a.log_time < x.log_time; });
  }
  return Status::Ok();
}

void Reader::MessageMerge::Emit(const Run& run, const Entry& e) {
  const std::uint8_t* rec = run.records + e.pos;
  Message m;
  m.channel_id = wire::LoadU16(rec);
  m.sequence = wire::LoadU32(rec + 2);
  m.log_time = e.log_time;
  m.publish_time = wire::LoadU64(rec + 14);
  m.data = reinterpret_cast<const std::byte*>(rec + wire::kMessagePrefixBytes);
  m.data_size = static_cast<std::size_t>(e.size - wire::kMessagePrefixBytes);
  const Route& r = routes_[m.channel_id];
  ++st_.messages;
  if (!callback_(MessageView{m, *r.channel, r.schema})) stop_ = true;
}

// The common case (chunks whose time ranges do not overlap): deliver the run until
// its next message could be preceded by one in the next block.
void Reader::MessageMerge::DeliverSingle() {
  Run& run = *active_[0];
  const bool bounded = by_time_ && next_ < order_.size();
  const Block* nb = bounded ? &r_.blocks_[order_[next_]] : nullptr;
  while (run.next < run.entries.size() && !stop_) {
    const Entry& e = run.entries[run.next];
    if (nb != nullptr &&
        (e.log_time > nb->start_time || (e.log_time == nb->start_time && run.offset > nb->offset))) {
      break;
    }
    ++run.next;
    Emit(run, e);
  }
}

// Several runs loaded: deliver the earliest pending message (ties: the earlier block).
void Reader::MessageMerge::DeliverEarliest() {
  std::size_t pick = 0;
  for (std::size_t i = 1; i < active_.size(); ++i) {
    const Entry& a = active_[i]->entries[active_[i]->next];
    const Entry& best = active_[pick]->entries[active_[pick]->next];
    if (a.log_time < best.log_time ||
        (a.log_time == best.log_time && active_[i]->offset < active_[pick]->offset)) {
      pick = i;
    }
  }
  Run& run = *active_[pick];
  Emit(run, run.entries[run.next++]);
}

// Retires finished runs (their buffers go back to the pool).
void Reader::MessageMerge::RetireFinished() {
  for (std::size_t i = 0; i < active_.size();) {
    if (active_[i]->next == active_[i]->entries.size()) {
      pool_.push_back(std::move(active_[i]));
      active_.erase(active_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
}

}  // namespace rover::mcap

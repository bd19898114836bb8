// The recorder's snapshot mode, on the writer thread: every item into the snapshot
// memory, triggers checked as items pass, a snapshot file opened at a trigger with the
// latched topics and the memory's [t - duration, now], then fed live until t + after
// and renamed into place (TriggerSnapshot is the one entry from other threads).
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <utility>

#include "recorder_internal.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/mcap/io.hpp"

namespace rover::record {
namespace {

constexpr double kNsPerS = 1e9;
// A snapshot closes this long (wall clock) after its end: samples up to its end may
// still be in DDS or the queue (the writer polls every kWriterPollMs).
constexpr std::uint64_t kCloseGraceNs = 300'000'000;

std::uint64_t Seconds(double s) { return s > 0.0 ? static_cast<std::uint64_t>(s * kNsPerS) : 0; }

std::uint64_t WallNs() { return static_cast<std::uint64_t>(rover::SystemClock::Instance().WallNs()); }

// "<directory>/<prefix>_20261223_081502.250_estop.mcap" (local time of the trigger).
std::string SnapshotPath(const SnapshotOptions& options, const SnapshotTrigger& trigger, int attempt) {
  const auto seconds = static_cast<std::time_t>(trigger.time_ns / 1'000'000'000);
  const auto millis = static_cast<unsigned>((trigger.time_ns / 1'000'000) % 1000);
  std::tm local{};
  localtime_r(&seconds, &local);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%d_%H%M%S", &local);
  char name[96];
  std::snprintf(name, sizeof(name), "_%s.%03u_%s", stamp, millis,
                std::string(TriggerKindName(trigger.kind)).c_str());
  std::string path = options.directory.empty() ? std::string(".") : options.directory;
  path += "/" + options.prefix + name;
  if (attempt > 0) path += "_" + std::to_string(attempt + 1);
  return path + ".mcap";
}

mcap::Metadata SnapshotMetadata(const OpenSnapshot& s, const SnapshotOptions& options) {
  mcap::Metadata m;
  m.name = "roverlink.snapshot";
  m.metadata["start_ns"] = std::to_string(s.start);
  m.metadata["end_ns"] = std::to_string(s.end);
  m.metadata["buffered_from_ns"] = std::to_string(s.buffered_from);
  m.metadata["duration_s"] = std::to_string(options.duration_s);
  m.metadata["after_s"] = std::to_string(options.after_s);
  m.metadata["triggers"] = std::to_string(s.triggers.size());
  for (std::size_t i = 0; i < s.triggers.size(); ++i) {
    const std::string key = "trigger_" + std::to_string(i) + "_";
    m.metadata[key + "time_ns"] = std::to_string(s.triggers[i].time_ns);
    m.metadata[key + "kind"] = std::string(TriggerKindName(s.triggers[i].kind));
    m.metadata[key + "reason"] = s.triggers[i].reason;
  }
  return m;
}

}  // namespace

void Recorder::TriggerSnapshot(const std::string& reason) {
  if (!impl_->SnapshotMode()) return;
  std::lock_guard<std::mutex> lock(impl_->trigger_mutex);
  impl_->requested_triggers.push_back({WallNs(), TriggerKind::kSignal, reason});
}

// The memory's evictions, per topic, for Stats() and the loss records: copied once per
// batch and when a snapshot opens, not per push (with the bound full every push evicts).
void Recorder::Impl::PublishEvictions() {
  const auto& evicted = snapshot_buffer->dropped();
  for (std::uint32_t i = 0; i < evicted.size(); ++i) Topic(i).snapshot_dropped.store(evicted[i]);
}

void Recorder::Impl::SnapshotItem(const Item& item) {
  TopicState& state = Topic(item.topic_index);
  const BufferedMessage message = ViewOf(item);
  if (!state.trigger_only) snapshot_buffer->Push(message, state.latched);
  if (snapshot != nullptr && !state.trigger_only && item.log_time >= snapshot->start &&
      item.log_time <= snapshot->end) {
    if (const mcap::Status status = WriteToSink(snapshot->sink, message); !status.ok()) {
      Fail(status);
      return;
    }
  }
  // After the write: a trigger that opens or extends a snapshot takes what it lacks,
  // this item included, from the memory.
  if (const auto trigger = detector->Check(state.description.topic, item.log_time, item.publish_time,
                                           item.bytes.data(), item.bytes.size())) {
    HandleTrigger(*trigger);
  }
}

void Recorder::Impl::HandleTrigger(const SnapshotTrigger& trigger) {
  const std::uint64_t before = Seconds(options.snapshot.duration_s);
  const std::uint64_t after = Seconds(options.snapshot.after_s);
  ROVER_LOG_INFO("snapshot trigger ({}): {}", TriggerKindName(trigger.kind), trigger.reason);
  mcap::Status status = mcap::Status::Ok();
  if (snapshot == nullptr) {
    status = OpenSnapshotFile(trigger);
  } else if (trigger.time_ns > snapshot->end + before) {
    waiting_triggers.push_back(trigger);
  } else {
    // Its span overlaps the open one: one file holds both. What arrived after the old
    // end was left out of the file; it comes from the memory now.
    snapshot->triggers.push_back(trigger);
    const std::uint64_t old_end = snapshot->end;
    if (trigger.time_ns + after > old_end) {
      snapshot->end = trigger.time_ns + after;
      snapshot_buffer->ForEachFrom(old_end + 1, [&](const BufferedMessage& m) {
        if (status.ok() && m.log_time_ns <= snapshot->end) status = WriteToSink(snapshot->sink, m);
      });
    }
  }
  if (!status.ok()) Fail(mcap::Status(status.code(), "snapshot: " + status.ToString()));
}

mcap::Status Recorder::Impl::OpenSnapshotFile(const SnapshotTrigger& trigger) {
  auto open = std::make_unique<OpenSnapshot>();
  const std::uint64_t before = Seconds(options.snapshot.duration_s);
  open->start = trigger.time_ns > before ? trigger.time_ns - before : 0;
  open->end = trigger.time_ns + Seconds(options.snapshot.after_s);
  open->buffered_from = snapshot_buffer->oldest_log_time_ns();
  open->triggers.push_back(trigger);
  // Two snapshots in one millisecond for the same kind get "_2", "_3", ...
  for (int attempt = 0; attempt < 100; ++attempt) {
    open->path = SnapshotPath(options.snapshot, trigger, attempt);
    std::error_code ec;
    if (!std::filesystem::exists(open->path, ec)) break;
  }
  ROVER_ASSIGN_OR_RETURN(auto output, mcap::AtomicFileWritable::Create(open->path));
  mcap::WriterOptions writer_options;
  writer_options.profile = options.profile;
  writer_options.compression = options.compression;
  writer_options.chunk_size_bytes = options.chunk_size_bytes;
  ROVER_RETURN_IF_ERROR(open->sink.writer.Open(std::move(output), writer_options));
  PublishEvictions();
  StartSink(open->sink);
  // The latched topics as they stood at the start, stamped with it, then the past.
  for (BufferedMessage m : snapshot_buffer->LatchedAt(open->start)) {
    m.log_time_ns = open->start;
    ROVER_RETURN_IF_ERROR(WriteToSink(open->sink, m));
  }
  mcap::Status status = mcap::Status::Ok();
  snapshot_buffer->ForEachFrom(open->start, [&](const BufferedMessage& m) {
    if (status.ok()) status = WriteToSink(open->sink, m);
  });
  ROVER_RETURN_IF_ERROR(status);
  snapshot = std::move(open);
  return mcap::Status::Ok();
}

mcap::Status Recorder::Impl::CloseSnapshotFile() {
  std::unique_ptr<OpenSnapshot> s = std::move(snapshot);
  ROVER_RETURN_IF_ERROR(s->sink.writer.WriteMetadata(SnapshotMetadata(*s, options.snapshot)));
  ROVER_RETURN_IF_ERROR(WriteLoss(s->sink));
  ROVER_RETURN_IF_ERROR(s->sink.writer.Close());
  ROVER_LOG_INFO("snapshot written: {} ({} messages, {:.2f} s, {} trigger{})", s->path, s->sink.messages,
                 static_cast<double>(s->end - s->start) / kNsPerS, s->triggers.size(),
                 s->triggers.size() == 1 ? "" : "s");
  std::lock_guard<std::mutex> lock(stats_mutex);
  snapshots.push_back(s->path);
  return mcap::Status::Ok();
}

// After each batch: the requested triggers, then the open snapshot closed once its end
// has passed (at once when finishing), then the triggers that waited for it.
void Recorder::Impl::ServeSnapshots(bool finishing) {
  PublishEvictions();
  std::vector<SnapshotTrigger> requested;
  {
    std::lock_guard<std::mutex> lock(trigger_mutex);
    requested.swap(requested_triggers);
  }
  for (const SnapshotTrigger& trigger : requested) HandleTrigger(trigger);
  while (snapshot != nullptr && !failed.load() && (finishing || WallNs() > snapshot->end + kCloseGraceNs)) {
    if (const mcap::Status status = CloseSnapshotFile(); !status.ok()) {
      Fail(mcap::Status(status.code(), "snapshot: " + status.ToString()));
      return;
    }
    while (snapshot == nullptr && !waiting_triggers.empty()) {
      const SnapshotTrigger next = waiting_triggers.front();
      waiting_triggers.pop_front();
      HandleTrigger(next);
    }
  }
}

}  // namespace rover::record

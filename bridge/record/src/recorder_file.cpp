// The recorder's file side, all on the writer thread (but the first file, opened by
// Create): the queue drained into MCAP, channels and schemas per file, splits by size
// or duration with the latched samples repeated, periodic flushes.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "recorder_internal.hpp"
#include "rover/common/log.hpp"
#include "rover/idl/schemas.hpp"
#include "rover/record/ros2_profile.hpp"

namespace rover::record {

std::string SplitPath(const std::string& path, std::size_t index) {
  const std::size_t slash = path.find_last_of('/');
  const std::size_t dot = path.find_last_of('.');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::string stem = has_ext ? path.substr(0, dot) : path;
  const std::string ext = has_ext ? path.substr(dot) : std::string(".mcap");
  char number[32];
  std::snprintf(number, sizeof(number), "_%03zu", index);
  return stem + number + ext;
}

mcap::Status Recorder::Impl::OpenFile() {
  const std::string path = Splitting() ? SplitPath(options.output_path, file_index) : options.output_path;
  mcap::WriterOptions writer_options;
  writer_options.profile = options.profile;
  writer_options.compression = options.compression;
  writer_options.chunk_size_bytes = options.chunk_size_bytes;
  mcap::Status status = file.writer.Open(path, writer_options);
  if (!status.ok()) return status;
  {
    std::lock_guard<std::mutex> lock(stats_mutex);
    files.push_back(path);
  }
  StartSink(file);
  return mcap::Status::Ok();
}

// A sink just opened: no channels yet, and the loss counters it will subtract.
void Recorder::Impl::StartSink(FileSink& sink) {
  sink.channel_ids.clear();
  sink.sequences.clear();
  sink.first_log_time = 0;
  sink.gaps = SeqGaps();
  sink.messages = 0;
  const auto count = static_cast<std::uint32_t>(topic_count.load());
  sink.loss_at_open.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) sink.loss_at_open[i] = CumulativeLoss(i);
}

Recorder::Impl::TopicState& Recorder::Impl::Topic(std::uint32_t topic_index) const {
  std::lock_guard<std::mutex> lock(topics_mutex);
  return *topics[topic_index];
}

TopicLoss Recorder::Impl::CumulativeLoss(std::uint32_t topic_index) const {
  const TopicState& t = Topic(topic_index);
  TopicLoss loss;
  loss.dds_lost = t.dds_lost.load(std::memory_order_relaxed);
  loss.queue_dropped = t.dropped.load(std::memory_order_relaxed);
  loss.snapshot_dropped = t.snapshot_dropped.load(std::memory_order_relaxed);
  return loss;
}

// The file's loss record, just before its summary: per recorded topic, what was lost
// while the file was open and the seq gaps between its own messages.
mcap::Status Recorder::Impl::WriteLoss(FileSink& sink) {
  std::vector<std::pair<std::string, TopicLoss>> rows;
  const auto count = static_cast<std::uint32_t>(topic_count.load());
  for (std::uint32_t i = 0; i < count; ++i) {
    const TopicState& t = Topic(i);
    if (t.trigger_only) continue;
    TopicLoss loss = CumulativeLoss(i);
    if (i < sink.loss_at_open.size()) loss -= sink.loss_at_open[i];
    loss.seq_gaps = sink.gaps.Gaps(i);
    rows.emplace_back(Ros2() ? Ros2TopicName(t.description.topic) : t.description.topic, loss);
  }
  return sink.writer.WriteMetadata(LossMetadata(rows));
}

// A new split file first gets the last sample of every latched topic instance, in the
// order they were received, stamped with the log time of the message that opens the
// file (their original time lies in an earlier file; play would wait for the gap).
mcap::Status Recorder::Impl::WriteLatched(mcap::Timestamp log_time) {
  std::vector<const Item*> items;
  for (const auto& [key, item] : latched) items.push_back(&item);
  std::stable_sort(items.begin(), items.end(),
                   [](const Item* a, const Item* b) { return a->log_time < b->log_time; });
  for (const Item* item : items) {
    BufferedMessage copy = ViewOf(*item);
    copy.log_time_ns = log_time;
    if (mcap::Status status = WriteToSink(file, copy); !status.ok()) return status;
  }
  return mcap::Status::Ok();
}

mcap::Status Recorder::Impl::CloseFile() {
  const std::uint64_t size = file.writer.BytesWritten();
  mcap::Status status = WriteLoss(file);
  if (status.ok()) status = file.writer.Close();
  closed_files_bytes += size;
  return status;
}

mcap::Result<std::uint16_t> Recorder::Impl::ChannelFor(FileSink& sink, std::uint32_t topic_index) {
  if (topic_index < sink.channel_ids.size() && sink.channel_ids[topic_index] != 0) {
    return sink.channel_ids[topic_index];
  }
  const TopicDescription description = Topic(topic_index).description;
  std::uint16_t schema_id = 0;
  mcap::Channel channel_record{0, 0, description.topic, "cdr", ToMetadata(description)};
  if (Ros2()) {
    // rosbag2's layout: ROS names, a ros2idl schema, the QoS as offered_qos_profiles.
    // A type the contract does not define has no schema (rosbag2 needs its package).
    channel_record.topic = Ros2TopicName(description.topic);
    channel_record.metadata = {{std::string(kOfferedQosKey), OfferedQosProfilesYaml(description.qos)}};
    if (const auto text = Ros2IdlSchema(description.type_name)) {
      auto id = sink.writer.AddSchema({0, Ros2TypeName(description.type_name), "ros2idl", *text});
      if (!id.ok()) return id.status();
      schema_id = id.value();
    }
  } else if (const auto schema = idl::SchemaForType(description.type_name)) {
    auto id = sink.writer.AddSchema({0, schema->name, schema->encoding, schema->text});
    if (!id.ok()) return id.status();
    schema_id = id.value();
  }
  channel_record.schema_id = schema_id;
  auto channel = sink.writer.AddChannel(channel_record);
  if (!channel.ok()) return channel.status();
  if (sink.channel_ids.size() <= topic_index) {
    sink.channel_ids.resize(topic_index + 1, 0);
    sink.sequences.resize(topic_index + 1, 0);
  }
  sink.channel_ids[topic_index] = channel.value();
  return channel.value();
}

mcap::Status Recorder::Impl::WriteItem(const Item& item) {
  if (Splitting() && file.first_log_time != 0) {
    const bool by_size =
        options.split_size_bytes > 0 && file.writer.BytesWritten() >= options.split_size_bytes;
    const bool by_time =
        options.split_duration_s > 0.0 && item.log_time > file.first_log_time &&
        static_cast<double>(item.log_time - file.first_log_time) * 1e-9 >= options.split_duration_s;
    if (by_size || by_time) {
      mcap::Status status = CloseFile();
      if (!status.ok()) return status;
      ++file_index;
      status = OpenFile();
      if (!status.ok()) return status;
      status = WriteLatched(item.log_time);
      if (!status.ok()) return status;
    }
  }
  TopicState& state = Topic(item.topic_index);
  if (Splitting() && state.latched) {
    std::array<std::uint8_t, 20> key{};
    std::memcpy(key.data(), &item.topic_index, 4);
    std::memcpy(key.data() + 4, item.instance.value, 16);
    Item& kept = latched[key];
    kept.topic_index = item.topic_index;
    kept.log_time = item.log_time;
    kept.publish_time = item.publish_time;
    kept.instance = item.instance;
    kept.bytes = item.bytes;
  }
  const std::uint64_t gaps_before = file.gaps.Gaps(item.topic_index);
  mcap::Status status = WriteToSink(file, ViewOf(item));
  if (!status.ok()) return status;
  state.seq_gaps.fetch_add(file.gaps.Gaps(item.topic_index) - gaps_before, std::memory_order_relaxed);
  written.fetch_add(1, std::memory_order_relaxed);
  payload_bytes.fetch_add(item.bytes.size(), std::memory_order_relaxed);
  state.messages.fetch_add(1, std::memory_order_relaxed);
  state.bytes.fetch_add(item.bytes.size(), std::memory_order_relaxed);
  return mcap::Status::Ok();
}

// Writes one message into a sink (no split decision) and counts its seq.
mcap::Status Recorder::Impl::WriteToSink(FileSink& sink, const BufferedMessage& message) {
  auto channel = ChannelFor(sink, message.topic_index);
  if (!channel.ok()) return channel.status();
  if (sink.first_log_time == 0) sink.first_log_time = message.log_time_ns;
  const std::uint32_t sequence = ++sink.sequences[message.topic_index];
  mcap::Status status = sink.writer.Write(
      {channel.value(), sequence, message.log_time_ns, message.publish_time_ns, message.data, message.size});
  if (!status.ok()) return status;
  ++sink.messages;
  if (Topic(message.topic_index).counting_seq) {
    if (const auto seq = SeqAfterKey(message.data, message.size)) {
      sink.gaps.Observe(message.topic_index, message.instance, *seq);
    }
  }
  return mcap::Status::Ok();
}

void Recorder::Impl::Fail(const mcap::Status& status) {
  std::lock_guard<std::mutex> lock(stats_mutex);
  if (error.ok()) {
    error = status;
    ROVER_LOG_ERROR("recording stopped: {}", error.ToString());
  }
  failed.store(true);
}

// One batch from the queue: into the continuous file, into the snapshot memory (and
// the open snapshot), through the triggers.
void Recorder::Impl::WriteBatch(const std::deque<Item>& batch) {
  for (const Item& item : batch) {
    if (failed.load()) return;
    if (options.write_file && !Topic(item.topic_index).trigger_only) {
      const mcap::Status status = WriteItem(item);
      if (!status.ok()) {
        Fail(status);
        return;
      }
    }
    if (SnapshotMode()) SnapshotItem(item);
  }
}

void Recorder::Impl::WriterLoop() {
  using Clock = std::chrono::steady_clock;
  const auto flush_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options.flush_interval_s > 0.0 ? options.flush_interval_s : 1.0));
  auto next_flush = Clock::now() + flush_period;
  std::deque<Item> batch;
  std::uint64_t flushed = 0;  // messages written when the file was last flushed
  for (;;) {
    bool finish = false;
    {
      std::unique_lock<std::mutex> lock(queue_mutex);
      const auto poll_until = std::min(next_flush, Clock::now() + std::chrono::milliseconds(kWriterPollMs));
      queue_cv.wait_until(lock, poll_until, [this] { return queue.size() >= kWakeBatch || writer_stop; });
      batch.swap(queue);
      queue_bytes = 0;
      finish = writer_stop && batch.empty();
    }
    WriteBatch(batch);
    batch.clear();
    if (SnapshotMode() && !failed.load()) ServeSnapshots(finish);
    file_bytes.store(closed_files_bytes + file.writer.BytesWritten(), std::memory_order_relaxed);
    if (Clock::now() >= next_flush) {
      // Bounded loss: what is flushed survives a SIGKILL (the kernel has it).
      if (!failed.load() && file.writer.IsOpen() && written.load() != flushed) {
        const mcap::Status status = file.writer.Flush();
        if (!status.ok()) Fail(status);
        flushed = written.load();
      }
      // The open snapshot too: a crash during the incident leaves a .partial that
      // `recover` rebuilds, up to the last flush.
      if (!failed.load() && snapshot != nullptr) {
        const mcap::Status status = snapshot->sink.writer.Flush();
        if (!status.ok()) Fail(mcap::Status(status.code(), "snapshot: " + status.ToString()));
      }
      next_flush = Clock::now() + flush_period;
    }
    if (finish) break;
  }
}

}  // namespace rover::record

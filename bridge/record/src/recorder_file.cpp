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
using topics::Durability;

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
  mcap::Status status = writer.Open(path, writer_options);
  if (!status.ok()) return status;
  {
    std::lock_guard<std::mutex> lock(stats_mutex);
    files.push_back(path);
  }
  channel_ids.clear();
  sequences.clear();
  file_first_log_time = 0;
  return mcap::Status::Ok();
}

bool Recorder::Impl::Latched(std::uint32_t topic_index) {
  std::lock_guard<std::mutex> lock(topics_mutex);
  return topics[topic_index]->description.qos.durability != Durability::kVolatile;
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
    Item copy;
    copy.topic_index = item->topic_index;
    copy.log_time = log_time;
    copy.publish_time = item->publish_time;
    copy.instance = item->instance;
    copy.bytes = item->bytes;
    if (mcap::Status status = WriteToFile(copy); !status.ok()) return status;
  }
  return mcap::Status::Ok();
}

mcap::Status Recorder::Impl::CloseFile() {
  const std::uint64_t size = writer.BytesWritten();
  mcap::Status status = writer.Close();
  closed_files_bytes += size;
  return status;
}

mcap::Result<std::uint16_t> Recorder::Impl::ChannelFor(std::uint32_t topic_index) {
  if (topic_index < channel_ids.size() && channel_ids[topic_index] != 0) return channel_ids[topic_index];
  TopicDescription description;
  {
    std::lock_guard<std::mutex> lock(topics_mutex);
    description = topics[topic_index]->description;
  }
  std::uint16_t schema_id = 0;
  mcap::Channel channel_record{0, 0, description.topic, "cdr", ToMetadata(description)};
  if (Ros2()) {
    // rosbag2's layout: ROS names, a ros2idl schema, the QoS as offered_qos_profiles.
    // A type the contract does not define has no schema (rosbag2 needs its package).
    channel_record.topic = Ros2TopicName(description.topic);
    channel_record.metadata = {{std::string(kOfferedQosKey), OfferedQosProfilesYaml(description.qos)}};
    if (const auto text = Ros2IdlSchema(description.type_name)) {
      auto id = writer.AddSchema({0, Ros2TypeName(description.type_name), "ros2idl", *text});
      if (!id.ok()) return id.status();
      schema_id = id.value();
    }
  } else if (const auto schema = idl::SchemaForType(description.type_name)) {
    auto id = writer.AddSchema({0, schema->name, schema->encoding, schema->text});
    if (!id.ok()) return id.status();
    schema_id = id.value();
  }
  channel_record.schema_id = schema_id;
  auto channel = writer.AddChannel(channel_record);
  if (!channel.ok()) return channel.status();
  if (channel_ids.size() <= topic_index) {
    channel_ids.resize(topic_index + 1, 0);
    sequences.resize(topic_index + 1, 0);
  }
  channel_ids[topic_index] = channel.value();
  return channel.value();
}

mcap::Status Recorder::Impl::WriteItem(const Item& item) {
  if (Splitting() && file_first_log_time != 0) {
    const bool by_size = options.split_size_bytes > 0 && writer.BytesWritten() >= options.split_size_bytes;
    const bool by_time =
        options.split_duration_s > 0.0 && item.log_time > file_first_log_time &&
        static_cast<double>(item.log_time - file_first_log_time) * 1e-9 >= options.split_duration_s;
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
  if (Splitting() && Latched(item.topic_index)) {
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
  return WriteToFile(item);
}

// Writes one sample into the open file (no split decision).
mcap::Status Recorder::Impl::WriteToFile(const Item& item) {
  auto channel = ChannelFor(item.topic_index);
  if (!channel.ok()) return channel.status();
  if (file_first_log_time == 0) file_first_log_time = item.log_time;
  const std::uint32_t sequence = ++sequences[item.topic_index];
  mcap::Status status = writer.Write(
      {channel.value(), sequence, item.log_time, item.publish_time, item.bytes.data(), item.bytes.size()});
  if (!status.ok()) return status;
  written.fetch_add(1, std::memory_order_relaxed);
  payload_bytes.fetch_add(item.bytes.size(), std::memory_order_relaxed);
  TopicState* state = nullptr;
  {
    std::lock_guard<std::mutex> lock(topics_mutex);
    state = topics[item.topic_index].get();
  }
  state->messages.fetch_add(1, std::memory_order_relaxed);
  state->bytes.fetch_add(item.bytes.size(), std::memory_order_relaxed);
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

void Recorder::Impl::WriterLoop() {
  using Clock = std::chrono::steady_clock;
  const auto flush_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(options.flush_interval_s > 0.0 ? options.flush_interval_s : 1.0));
  auto next_flush = Clock::now() + flush_period;
  std::deque<Item> batch;
  bool dirty = false;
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
    if (!failed.load()) {
      for (const Item& item : batch) {
        const mcap::Status status = WriteItem(item);
        if (!status.ok()) {
          Fail(status);
          break;
        }
        dirty = true;
      }
    }
    batch.clear();
    file_bytes.store(closed_files_bytes + writer.BytesWritten(), std::memory_order_relaxed);
    if (Clock::now() >= next_flush) {
      // Bounded loss: what is flushed survives a SIGKILL (the kernel has it).
      if (dirty && !failed.load() && writer.IsOpen()) {
        const mcap::Status status = writer.Flush();
        if (!status.ok()) Fail(status);
        dirty = false;
      }
      next_flush = Clock::now() + flush_period;
    }
    if (finish) break;
  }
}

}  // namespace rover::record

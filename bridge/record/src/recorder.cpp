#include "rover/record/recorder.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantFactoryQos.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <mutex>
#include <thread>
#include <utility>

#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/qos.hpp"
#include "rover/dds/raw_type.hpp"
#include "rover/idl/schemas.hpp"
#include "rover/mcap/writer.hpp"
#include "rover/record/qos_metadata.hpp"
#include "rover/record/ros2_profile.hpp"

namespace rover::record {
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using topics::Durability;
using topics::Reliability;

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

namespace {

std::uint64_t ToNs(const rtps::Time_t& t) {
  const std::int64_t ns =
      static_cast<std::int64_t>(t.seconds()) * 1'000'000'000 + static_cast<std::int64_t>(t.nanosec());
  return ns > 0 ? static_cast<std::uint64_t>(ns) : 0;
}

constexpr std::size_t kWakeBatch = 256;
constexpr int kWriterPollMs = 10;

// One sample on its way to the file.
struct Item {
  std::uint32_t topic_index = 0;
  mcap::Timestamp log_time = 0;
  mcap::Timestamp publish_time = 0;
  std::vector<std::byte> bytes;
  rtps::InstanceHandle_t instance;  // the sample's instance (latched topics keep one per instance)
};

struct DiscoveredWriter {
  TopicDescription description;
};

}  // namespace

struct Recorder::Impl {
  // --- per topic (append-only vector, guarded by topics_mutex) ---------------------
  struct TopicState;
  struct ReaderListener final : fdds::DataReaderListener {
    ReaderListener(Impl* owner, std::uint32_t index) : impl(owner), topic_index(index) {}
    void on_data_available(fdds::DataReader* reader) override { impl->OnData(reader, topic_index); }
    void on_subscription_matched(fdds::DataReader* /*reader*/,
                                 const fdds::SubscriptionMatchedStatus& status) override {
      if (impl->options.observer != nullptr)
        impl->options.observer->OnWriters(topic_index, status.current_count);
    }
    Impl* impl;
    std::uint32_t topic_index;
  };
  struct TopicState {
    TopicDescription description;
    bool has_schema = false;
    std::unique_ptr<ReaderListener> listener;
    fdds::DataReader* reader = nullptr;
    std::atomic<std::uint64_t> messages{0};
    std::atomic<std::uint64_t> bytes{0};
    std::atomic<std::uint64_t> dropped{0};
  };

  Impl(dds::Participant& p, RecorderOptions o) : participant(p), options(std::move(o)) {}

  // --- DDS side ---------------------------------------------------------------------
  struct DiscoveryListener final : fdds::DomainParticipantListener {
    explicit DiscoveryListener(Impl* owner) : impl(owner) {}
    void on_publisher_discovery(fdds::DomainParticipant* /*participant*/,
                                rtps::WriterDiscoveryInfo&& info) override {
      if (info.status != rtps::WriterDiscoveryInfo::DISCOVERED_WRITER) return;
      impl->OnWriterDiscovered(info.info);
    }
    Impl* impl;
  };

  void OnWriterDiscovered(const rtps::WriterProxyData& data) {
    if (data.guid().guidPrefix == own_prefix) return;  // our own (there are none, but be safe)
    DiscoveredWriter found;
    found.description.topic = data.topicName().to_string();
    found.description.type_name = SchemaNameOf(data.typeName().to_string());
    found.description.keyed = data.topicKind() == rtps::WITH_KEY;
    // The writer's offered QoS, as recorded (all four durabilities: the metadata keeps
    // what was offered, the player decides what it can serve).
    found.description.qos.reliability = dds::FromFastDds(data.m_qos.m_reliability.kind);
    found.description.qos.durability = dds::FromFastDds(data.m_qos.m_durability.kind);
    // Entities are not created inside a Fast DDS discovery callback (it holds discovery
    // locks); the control thread does it.
    {
      std::lock_guard<std::mutex> lock(pending_mutex);
      pending.push_back(std::move(found));
    }
    pending_cv.notify_one();
  }

  void ControlLoop() {
    std::unique_lock<std::mutex> lock(pending_mutex);
    while (!stopping) {
      pending_cv.wait(lock, [this] { return stopping || !pending.empty(); });
      while (!pending.empty() && !stopping) {
        DiscoveredWriter next = std::move(pending.front());
        pending.pop_front();
        lock.unlock();
        Subscribe(next.description);
        lock.lock();
      }
    }
  }

  void Subscribe(const TopicDescription& description) {
    if (!options.filter.Accepts(description.topic)) {
      if (ignored_topics.insert(description.topic).second) {
        ROVER_LOG_INFO("not recording {} (filtered out)", description.topic);
      }
      return;
    }
    {
      std::lock_guard<std::mutex> lock(topics_mutex);
      for (const auto& t : topics) {
        if (t->description.topic != description.topic) continue;
        const auto& have = t->description;
        if (have.type_name != description.type_name) {
          ROVER_LOG_WARN("{}: another writer uses type {} (recording {}); its samples are not recorded",
                         description.topic, description.type_name, have.type_name);
        } else if ((have.qos.reliability == Reliability::kReliable &&
                    description.qos.reliability != Reliability::kReliable) ||
                   (have.qos.durability != Durability::kVolatile &&
                    description.qos.durability == Durability::kVolatile)) {
          ROVER_LOG_WARN(
              "{}: another writer offers weaker QoS ({}, {}) than the first ({}, {}); "
              "it does not match the recorder's reader",
              description.topic, ReliabilityName(description.qos.reliability),
              DurabilityName(description.qos.durability), ReliabilityName(have.qos.reliability),
              DurabilityName(have.qos.durability));
        }
        return;
      }
    }
    auto* topic =
        participant.GetTopic(description.topic, new dds::RawType(description.type_name, description.keyed));
    if (topic == nullptr) {
      ROVER_LOG_ERROR("{}: cannot create the topic with type {}", description.topic, description.type_name);
      return;
    }
    auto state = std::make_unique<TopicState>();
    state->description = description;
    state->has_schema = idl::SchemaForType(description.type_name).has_value();

    // The reader asks for what the first writer offers: it matches that writer and any
    // writer that offers at least as much (weaker ones are warned about above).
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    qos.reliability().kind = dds::ToFastDds(description.qos.reliability);
    qos.durability().kind = dds::ToFastDds(description.qos.durability);
    // KEEP_ALL: a reliable writer is never told a sample was received before we took
    // it, so nothing is overwritten in the reader; the listener takes at once.
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    qos.resource_limits().max_instances = 64;
    qos.resource_limits().max_samples_per_instance = 4096;
    qos.resource_limits().max_samples = 64 * 4096;
    qos.resource_limits().allocated_samples = 256;
    qos.endpoint().history_memory_policy = rtps::DYNAMIC_RESERVE_MEMORY_MODE;

    const auto index = static_cast<std::uint32_t>(topic_count.load());
    state->listener = std::make_unique<ReaderListener>(this, index);
    TopicState* raw_state = state.get();
    if (options.observer != nullptr) options.observer->OnTopic(index, description);
    {
      // Publish the state before the reader exists: its first callback may come at once.
      std::lock_guard<std::mutex> lock(topics_mutex);
      topics.push_back(std::move(state));
      topic_count.store(topics.size());
    }
    raw_state->reader = participant.subscriber()->create_datareader(topic, qos, raw_state->listener.get());
    if (raw_state->reader == nullptr) {
      ROVER_LOG_ERROR("{}: cannot create a reader (type {})", description.topic, description.type_name);
      return;
    }
    ROVER_LOG_INFO("recording {} [{}{}] {} {}", description.topic, description.type_name,
                   raw_state->has_schema ? "" : ", no schema", ReliabilityName(description.qos.reliability),
                   DurabilityName(description.qos.durability));
  }

  void OnData(fdds::DataReader* reader, std::uint32_t topic_index) {
    dds::RawSample sample;
    fdds::SampleInfo info;
    TopicState* state = nullptr;
    {
      std::lock_guard<std::mutex> lock(topics_mutex);
      state = topics[topic_index].get();
    }
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      received.fetch_add(1, std::memory_order_relaxed);
      Item item;
      item.topic_index = topic_index;
      const std::uint64_t reception = ToNs(info.reception_timestamp);
      item.log_time =
          reception != 0 ? reception : static_cast<std::uint64_t>(rover::SystemClock::Instance().WallNs());
      item.publish_time = ToNs(info.source_timestamp);
      item.instance = info.instance_handle;
      if (options.observer != nullptr) options.observer->OnSample(topic_index, item.log_time, sample.bytes);
      if (!options.write_file) continue;
      item.bytes = std::move(sample.bytes);
      sample.bytes.clear();
      const std::size_t size = item.bytes.size();
      {
        std::lock_guard<std::mutex> lock(queue_mutex);
        if (queue.size() >= options.queue_max_messages || queue_bytes + size > options.queue_max_bytes) {
          dropped.fetch_add(1, std::memory_order_relaxed);
          state->dropped.fetch_add(1, std::memory_order_relaxed);
          continue;
        }
        queue_bytes += size;
        queue.push_back(std::move(item));
        if (queue.size() > queue_high_water) queue_high_water = queue.size();
        // No wake-up per sample (a futex call and a context switch each, 10k/s at
        // 10 kHz): the writer polls every kWriterPollMs and is woken early only when a
        // batch has piled up.
        if (queue.size() != kWakeBatch) continue;
      }
      queue_cv.notify_one();
    }
  }

  // --- file side (writer thread only, except Open of the first file) ---------------
  mcap::Status OpenFile() {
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

  bool Splitting() const { return options.split_size_bytes > 0 || options.split_duration_s > 0.0; }
  bool Ros2() const { return options.profile == kRos2Profile; }

  bool Latched(std::uint32_t topic_index) {
    std::lock_guard<std::mutex> lock(topics_mutex);
    return topics[topic_index]->description.qos.durability != Durability::kVolatile;
  }

  // A new split file first gets the last sample of every latched topic instance, in the
  // order they were received, stamped with the log time of the message that opens the
  // file (their original time lies in an earlier file; play would wait for the gap).
  mcap::Status WriteLatched(mcap::Timestamp log_time) {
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

  mcap::Status CloseFile() {
    const std::uint64_t size = writer.BytesWritten();
    mcap::Status status = writer.Close();
    closed_files_bytes += size;
    return status;
  }

  mcap::Result<std::uint16_t> ChannelFor(std::uint32_t topic_index) {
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

  mcap::Status WriteItem(const Item& item) {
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
  mcap::Status WriteToFile(const Item& item) {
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

  void Fail(const mcap::Status& status) {
    std::lock_guard<std::mutex> lock(stats_mutex);
    if (error.empty()) {
      error = status.ToString();
      ROVER_LOG_ERROR("recording stopped: {}", error);
    }
    failed.store(true);
  }

  void WriterLoop() {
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

  dds::Participant& participant;
  RecorderOptions options;
  rtps::GuidPrefix_t own_prefix;
  DiscoveryListener discovery_listener{this};

  std::mutex pending_mutex;
  std::condition_variable pending_cv;
  std::deque<DiscoveredWriter> pending;
  bool stopping = false;                 // guarded by pending_mutex
  std::set<std::string> ignored_topics;  // control thread only

  mutable std::mutex topics_mutex;
  std::vector<std::unique_ptr<TopicState>> topics;
  std::atomic<std::size_t> topic_count{0};

  std::mutex queue_mutex;
  std::condition_variable queue_cv;
  std::deque<Item> queue;
  std::uint64_t queue_bytes = 0;
  std::uint64_t queue_high_water = 0;
  bool writer_stop = false;  // guarded by queue_mutex

  mcap::Writer writer;
  // Last sample per (topic index, instance handle) of the transient-local topics, kept
  // while splitting (writer thread only).
  std::map<std::array<std::uint8_t, 20>, Item> latched;
  std::vector<std::uint16_t> channel_ids;  // by topic index, for the open file (0 = not yet)
  std::vector<std::uint32_t> sequences;
  std::size_t file_index = 0;
  mcap::Timestamp file_first_log_time = 0;
  std::uint64_t closed_files_bytes = 0;

  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::uint64_t> payload_bytes{0};
  std::atomic<std::uint64_t> file_bytes{0};
  std::atomic<bool> failed{false};
  mutable std::mutex stats_mutex;
  std::vector<std::string> files;
  std::string error;

  std::thread control_thread;
  std::thread writer_thread;
  bool stopped = false;
  mcap::Status stop_status;
};

Result<std::unique_ptr<Recorder>> Recorder::Create(dds::Participant& participant,
                                                   const RecorderOptions& options) {
  auto impl = std::make_unique<Impl>(participant, options);
  const mcap::Status status = options.write_file ? impl->OpenFile() : mcap::Status::Ok();
  if (!status.ok()) {
    return Status(status.code(), "cannot create " + options.output_path + ": " + status.ToString());
  }
  impl->own_prefix = participant.native()->guid().guidPrefix;
  if (options.write_file) impl->writer_thread = std::thread([p = impl.get()] { p->WriterLoop(); });
  impl->control_thread = std::thread([p = impl.get()] { p->ControlLoop(); });
  // Discovery callbacks need no status mask; they are delivered to any listener.
  participant.native()->set_listener(&impl->discovery_listener, fdds::StatusMask::none());
  // A participant created disabled (CreateDisabledParticipant) starts discovery only
  // now, with the listener in place, so no writer can be discovered unseen.
  if (!participant.native()->is_enabled() && participant.native()->enable() != ReturnCode_t::RETCODE_OK) {
    std::unique_ptr<Recorder> failed(new Recorder(std::move(impl)));
    (void)failed->Stop();
    return Status(StatusCode::kUnavailable, "cannot enable the DDS participant");
  }
  return Result<std::unique_ptr<Recorder>>(std::unique_ptr<Recorder>(new Recorder(std::move(impl))));
}

Recorder::Recorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Recorder::~Recorder() { (void)Stop(); }

mcap::Status Recorder::Stop() {
  Impl& d = *impl_;
  if (d.stopped) return d.stop_status;
  d.stopped = true;
  d.participant.native()->set_listener(nullptr);
  {
    std::lock_guard<std::mutex> lock(d.pending_mutex);
    d.stopping = true;
  }
  d.pending_cv.notify_all();
  if (d.control_thread.joinable()) d.control_thread.join();
  // No more samples: detach and delete every reader before the queue is drained.
  {
    std::lock_guard<std::mutex> lock(d.topics_mutex);
    for (auto& t : d.topics) {
      if (t->reader != nullptr) t->reader->set_listener(nullptr);
    }
  }
  for (auto& t : d.topics) {
    if (t->reader != nullptr) {
      d.participant.subscriber()->delete_datareader(t->reader);
      t->reader = nullptr;
    }
  }
  {
    std::lock_guard<std::mutex> lock(d.queue_mutex);
    d.writer_stop = true;
  }
  d.queue_cv.notify_all();
  if (d.writer_thread.joinable()) d.writer_thread.join();
  if (d.options.write_file) {
    mcap::Status status = d.writer.Close();
    if (!status.ok()) d.Fail(status);
  }
  {
    std::lock_guard<std::mutex> lock(d.stats_mutex);
    std::uint64_t total = 0;
    for (const auto& file : d.files) {
      std::error_code ec;
      const auto size = std::filesystem::file_size(file, ec);
      if (!ec) total += size;
    }
    d.file_bytes.store(total);
    d.stop_status = d.error.empty() ? mcap::Status::Ok() : mcap::Status(mcap::StatusCode::kIoError, d.error);
  }
  return d.stop_status;
}

RecorderStats Recorder::Stats() const {
  const Impl& d = *impl_;
  RecorderStats s;
  s.received = d.received.load();
  s.written = d.written.load();
  s.dropped = d.dropped.load();
  s.payload_bytes = d.payload_bytes.load();
  s.file_bytes = d.file_bytes.load();
  s.topics = d.topic_count.load();
  {
    std::lock_guard<std::mutex> lock(const_cast<Impl&>(d).queue_mutex);
    s.queue_high_water = d.queue_high_water;
  }
  std::lock_guard<std::mutex> lock(d.stats_mutex);
  s.files = d.files;
  s.error = d.error;
  return s;
}

std::vector<TopicStats> Recorder::Topics() const {
  std::vector<TopicStats> out;
  std::lock_guard<std::mutex> lock(impl_->topics_mutex);
  for (const auto& t : impl_->topics) {
    TopicStats s;
    s.topic = t->description.topic;
    s.type_name = t->description.type_name;
    s.has_schema = t->has_schema;
    s.reliability = ReliabilityName(t->description.qos.reliability);
    s.durability = DurabilityName(t->description.qos.durability);
    s.messages = t->messages.load();
    s.bytes = t->bytes.load();
    s.dropped = t->dropped.load();
    out.push_back(std::move(s));
  }
  return out;
}

bool Recorder::Failed() const { return impl_->failed.load(); }

Result<std::unique_ptr<dds::Participant>> CreateDisabledParticipant(const dds::ParticipantOptions& options) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantFactoryQos saved;
  factory->get_qos(saved);
  fdds::DomainParticipantFactoryQos disabled = saved;
  disabled.entity_factory().autoenable_created_entities = false;
  factory->set_qos(disabled);
  auto participant = dds::Participant::Create(options);
  factory->set_qos(saved);
  return participant;
}

}  // namespace rover::record

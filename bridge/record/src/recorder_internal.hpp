#pragma once
// What the recorder's sources share (internal): Recorder::Impl, its DDS side
// (recorder_dds.cpp: discovery, one raw reader per accepted topic, samples into the
// queue), its file side (recorder_file.cpp: the writer thread, MCAP files, splits,
// loss records) and its snapshots (recorder_snapshot.cpp: the memory, triggers,
// snapshot files), which meet at the queue and the topic table.
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstring>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "rover/dds/raw_reader.hpp"
#include "rover/mcap/writer.hpp"
#include "rover/record/recorder.hpp"
#include "rover/record/ros2_profile.hpp"
#include "rover/record/snapshot_buffer.hpp"

namespace rover::record {
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

// The writer thread polls the queue every kWriterPollMs and is woken early once
// kWakeBatch samples wait (recorder_dds.cpp's OnData says why).
inline constexpr std::size_t kWakeBatch = 256;
inline constexpr int kWriterPollMs = 10;

// One sample on its way to the file.
struct Item {
  std::uint32_t topic_index = 0;
  mcap::Timestamp log_time = 0;
  mcap::Timestamp publish_time = 0;
  std::vector<std::byte> bytes;
  rtps::InstanceHandle_t instance;  // the sample's instance (latched topics keep one per instance)
};

// An item as the sinks and the snapshot memory take it (its bytes stay the item's).
inline BufferedMessage ViewOf(const Item& item) {
  BufferedMessage m;
  m.topic_index = item.topic_index;
  m.log_time_ns = item.log_time;
  m.publish_time_ns = item.publish_time;
  std::memcpy(m.instance.data(), item.instance.value, m.instance.size());
  m.data = item.bytes.data();
  m.size = item.bytes.size();
  return m;
}

struct DiscoveredWriter {
  TopicDescription description;
};

// One MCAP file being written: the continuous recording's current file or a snapshot.
// Channels and sequences are per file; the seq gaps are those of its own messages, the
// other losses are counted from the cumulative counters it saw when it opened.
struct FileSink {
  mcap::Writer writer;
  std::vector<std::uint16_t> channel_ids;  // by topic index (0 = not yet)
  std::vector<std::uint32_t> sequences;
  mcap::Timestamp first_log_time = 0;
  SeqGaps gaps;
  std::vector<TopicLoss> loss_at_open;  // by topic index
  std::uint64_t messages = 0;
};

// The snapshot being written.
struct OpenSnapshot {
  FileSink sink;
  std::string path;
  mcap::Timestamp start = 0;  // [ns] log time
  mcap::Timestamp end = 0;
  mcap::Timestamp buffered_from = 0;  // the oldest message the memory held at the trigger
  std::vector<SnapshotTrigger> triggers;
};

struct Recorder::Impl {
  // --- per topic (append-only vector, guarded by topics_mutex) ---------------------
  struct TopicState {
    TopicDescription description;
    bool has_schema = false;
    std::unique_ptr<dds::RawReader> reader;
    bool latched = false;       // transient local or stronger: kept per instance
    bool trigger_only = false;  // filtered out, subscribed only for its snapshot triggers
    bool counting_seq = false;  // its type's seq counts +1 per sample (loss.hpp)
    std::atomic<std::uint64_t> received{0};
    std::atomic<std::uint64_t> messages{0};
    std::atomic<std::uint64_t> bytes{0};
    std::atomic<std::uint64_t> dropped{0};  // queue full
    std::atomic<std::uint64_t> dds_lost{0};
    std::atomic<std::uint64_t> seq_gaps{0};  // in the continuous files
    std::atomic<std::uint64_t> snapshot_dropped{0};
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
    // The participant's own listener watches its discovery servers (Participant::listener).
    void on_participant_discovery(fdds::DomainParticipant* participant,
                                  rtps::ParticipantDiscoveryInfo&& info) override {
      if (next != nullptr) next->on_participant_discovery(participant, std::move(info));
    }
    Impl* impl;
    fdds::DomainParticipantListener* next = nullptr;
  };

  void OnWriterDiscovered(const rtps::WriterProxyData& data);
  void ControlLoop();
  void Subscribe(const TopicDescription& description);
  bool KnownTopic(const TopicDescription& description) const;
  void OnSample(TopicState& state, std::uint32_t topic_index, dds::RawSample& sample,
                const dds::RawSampleInfo& info);

  // --- file side (writer thread only, except Open of the first file) ---------------
  mcap::Status OpenFile();
  bool Splitting() const { return options.split_size_bytes > 0 || options.split_duration_s > 0.0; }
  bool Ros2() const { return options.profile == kRos2Profile; }
  bool SnapshotMode() const { return options.snapshot.duration_s > 0.0; }
  bool Queued() const { return options.write_file || SnapshotMode(); }
  TopicState& Topic(std::uint32_t topic_index) const;
  mcap::Status WriteLatched(mcap::Timestamp log_time);
  mcap::Status CloseFile();
  void StartSink(FileSink& sink);
  mcap::Result<std::uint16_t> ChannelFor(FileSink& sink, std::uint32_t topic_index);
  mcap::Status WriteItem(const Item& item);
  mcap::Status WriteToSink(FileSink& sink, const BufferedMessage& message);
  TopicLoss CumulativeLoss(std::uint32_t topic_index) const;
  mcap::Status WriteLoss(FileSink& sink);
  void Fail(const mcap::Status& status);
  void WriteBatch(const std::deque<Item>& batch);
  void WriterLoop();

  // --- snapshots (writer thread only, but TriggerSnapshot) --------------------------
  void PublishEvictions();
  void SnapshotItem(const Item& item);
  void HandleTrigger(const SnapshotTrigger& trigger);
  mcap::Status OpenSnapshotFile(const SnapshotTrigger& trigger);
  mcap::Status CloseSnapshotFile();
  void ServeSnapshots(bool finishing);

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

  FileSink file;  // the continuous recording's open file
  // Last sample per (topic index, instance handle) of the transient-local topics, kept
  // while splitting (writer thread only).
  std::map<std::array<std::uint8_t, 20>, Item> latched;
  std::size_t file_index = 0;
  std::uint64_t closed_files_bytes = 0;

  std::unique_ptr<SnapshotBuffer> snapshot_buffer;  // snapshot mode only
  std::unique_ptr<TriggerDetector> detector;        // snapshot mode only
  std::unique_ptr<OpenSnapshot> snapshot;           // the one being written
  std::deque<SnapshotTrigger> waiting_triggers;     // beyond the open snapshot's span
  std::mutex trigger_mutex;
  std::vector<SnapshotTrigger> requested_triggers;  // TriggerSnapshot's, guarded by trigger_mutex

  std::atomic<std::uint64_t> received{0};
  std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::uint64_t> payload_bytes{0};
  std::atomic<std::uint64_t> file_bytes{0};
  std::atomic<bool> failed{false};
  mutable std::mutex stats_mutex;
  std::vector<std::string> files;
  std::vector<std::string> snapshots;
  mcap::Status error;  // the first write error, as the writer gave it (code and message)

  std::thread control_thread;
  std::thread writer_thread;
  bool stopped = false;
  mcap::Status stop_status;
};

}  // namespace rover::record

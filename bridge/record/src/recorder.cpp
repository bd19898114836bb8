// The recorder's public face: Create (first file, threads, discovery on), Stop (readers
// gone, queue drained, file closed) and what it reports.
#include "rover/record/recorder.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantFactoryQos.hpp>

#include <filesystem>
#include <utility>

#include "recorder_internal.hpp"
#include "rover/common/clock.hpp"

namespace rover::record {

Result<std::unique_ptr<Recorder>> Recorder::Create(dds::Participant& participant,
                                                   const RecorderOptions& options) {
  auto impl = std::make_unique<Impl>(participant, options);
  const mcap::Status status = options.write_file ? impl->OpenFile() : mcap::Status::Ok();
  if (!status.ok()) {
    return Status(status.code(), "cannot create " + options.output_path + ": " + status.ToString());
  }
  if (impl->SnapshotMode()) {
    const SnapshotOptions& snapshot = options.snapshot;
    // Made now, so that a directory that cannot be is a usage error at start, not a
    // failed write at the first incident.
    std::error_code ec;
    std::filesystem::create_directories(snapshot.directory, ec);
    if (ec || !std::filesystem::is_directory(snapshot.directory)) {
      return Status(StatusCode::kInvalidArgument, "cannot create the snapshot directory " +
                                                      snapshot.directory +
                                                      (ec ? ": " + ec.message() : ": not a directory"));
    }
    impl->snapshot_buffer = std::make_unique<SnapshotBuffer>(
        static_cast<std::uint64_t>(snapshot.duration_s * 1e9), snapshot.max_bytes);
    impl->detector = std::make_unique<TriggerDetector>(
        snapshot.triggers, static_cast<std::uint64_t>(rover::SystemClock::Instance().WallNs()));
  }
  impl->own_prefix = participant.native()->guid().guidPrefix;
  if (impl->Queued()) impl->writer_thread = std::thread([p = impl.get()] { p->WriterLoop(); });
  impl->control_thread = std::thread([p = impl.get()] { p->ControlLoop(); });
  // Discovery callbacks need no status mask; they are delivered to any listener.
  impl->discovery_listener.next = participant.listener();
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
  d.participant.native()->set_listener(d.discovery_listener.next, fdds::StatusMask::none());
  {
    std::lock_guard<std::mutex> lock(d.pending_mutex);
    d.stopping = true;
  }
  d.pending_cv.notify_all();
  if (d.control_thread.joinable()) d.control_thread.join();
  // No more samples: every reader detached first, so that all topics stop at once
  // (deleting a reader takes a while), then deleted, before the queue is drained.
  {
    std::lock_guard<std::mutex> lock(d.topics_mutex);
    for (auto& t : d.topics) {
      if (t->reader != nullptr) t->reader->native()->set_listener(nullptr);
    }
  }
  for (auto& t : d.topics) t->reader.reset();
  {
    std::lock_guard<std::mutex> lock(d.queue_mutex);
    d.writer_stop = true;
  }
  d.queue_cv.notify_all();
  if (d.writer_thread.joinable()) d.writer_thread.join();
  if (d.options.write_file) {
    mcap::Status status = d.CloseFile();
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
    d.stop_status = d.error;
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
  for (const TopicStats& t : Topics()) {
    s.snapshot_dropped += t.loss.snapshot_dropped;
    s.lost += t.loss.Total();
  }
  std::lock_guard<std::mutex> lock(d.stats_mutex);
  s.files = d.files;
  s.snapshots = d.snapshots;
  s.error = d.error.ok() ? std::string() : d.error.ToString();
  return s;
}

std::vector<TopicStats> Recorder::Topics() const {
  std::vector<TopicStats> out;
  std::lock_guard<std::mutex> lock(impl_->topics_mutex);
  for (const auto& t : impl_->topics) {
    if (t->trigger_only) continue;
    TopicStats s;
    s.topic = t->description.topic;
    s.type_name = t->description.type_name;
    s.has_schema = t->has_schema;
    s.reliability = ReliabilityName(t->description.qos.reliability);
    s.durability = DurabilityName(t->description.qos.durability);
    s.received = t->received.load();
    s.messages = t->messages.load();
    s.bytes = t->bytes.load();
    s.loss.dds_lost = t->dds_lost.load();
    s.loss.queue_dropped = t->dropped.load();
    s.loss.snapshot_dropped = t->snapshot_dropped.load();
    s.loss.seq_gaps = t->seq_gaps.load();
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

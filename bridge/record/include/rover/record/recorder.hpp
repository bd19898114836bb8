#pragma once
// DDS -> MCAP recorder. Discovers remote writers through the participant listener,
// subscribes to each accepted topic with a raw reader (dds::RawReader: the payload bytes
// as received, never deserialized) whose reliability and durability mirror the writer's,
// and hands every sample through a bounded queue to one writer thread that owns the
// MCAP file (DDS callbacks never touch the disk). Each split file opens with the last
// sample of every transient-local topic instance (description, e-stop), re-stamped
// with the file's first log time, so that every file stands on its own. Every file
// ends with what was lost on its way (loss.hpp).
//
// Snapshot mode (SnapshotOptions) keeps the last seconds of every topic in memory
// (snapshot_buffer.hpp) and writes them to a file of their own when a trigger fires
// (snapshot_triggers.hpp, TriggerSnapshot), beside a continuous recording or instead
// of it.
//
//   auto recorder = record::Recorder::Create(participant, options);  // a Result
//   ... (*recorder)->Stats() ...
//   (*recorder)->Stop();   // drains the queue, writes the summary, closes the file
#include <functional>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rover/dds/participant.hpp"
#include "rover/mcap/records.hpp"
#include "rover/mcap/status.hpp"
#include "rover/record/loss.hpp"
#include "rover/record/qos_metadata.hpp"
#include "rover/record/snapshot_triggers.hpp"
#include "rover/record/topic_filter.hpp"

namespace rover::record {

/// Sees what the recorder sees, to serve it live (rover-bridge live / record --live)
/// from the same discovery, filters and raw readers. Indices are the recorder's topic
/// indices (stable, never reused). Every call may come from a Fast DDS thread and must
/// return at once: copy, queue, never block.
class SampleObserver {
 public:
  virtual ~SampleObserver() = default;
  /// The recorder subscribed to a new topic (before its first sample).
  virtual void OnTopic(std::uint32_t index, const TopicDescription& description) = 0;
  /// The number of writers matched to the topic's reader changed (0: it vanished).
  virtual void OnWriters(std::uint32_t index, int writers) = 0;
  /// One raw sample (CDR, encapsulation header included) with its receive time.
  virtual void OnSample(std::uint32_t index, std::uint64_t log_time_ns,
                        const std::vector<std::byte>& bytes) = 0;
};

/// Snapshot mode (docs/MCAP.md "Snapshot mode"). Each snapshot holds [t - duration_s,
/// t + after_s] around the trigger at t, opens with the latched topics, carries its
/// triggers in a "roverlink.snapshot" metadata record and is written under a temporary
/// name, renamed when complete. A trigger within a snapshot's span extends it; a later
/// one waits for the next file.
struct SnapshotOptions {
  double duration_s = 0.0;  ///< [s] the past each snapshot holds; 0 = no snapshot mode
  double after_s = 2.0;     ///< [s] recorded into the snapshot after its trigger
  std::uint64_t max_bytes = std::uint64_t{256} * 1024 * 1024;  ///< [bytes] memory bound
  /// Files are "<directory>/<prefix>_<local time>_<trigger kind>.mcap".
  std::string directory = ".";
  std::string prefix = "snapshot";
  AutoTriggers triggers;
};

struct RecorderOptions {
  /// Output file. With splitting, "<stem>_000<ext>", "<stem>_001<ext>", ...
  std::string output_path = "recording.mcap";
  TopicFilter filter;
  mcap::Compression compression = mcap::Compression::kZstd;
  /// [bytes] uncompressed chunk size target.
  std::uint64_t chunk_size_bytes = 1024 * 1024;
  /// [s] the open chunk of every open file (the continuous one, a snapshot) is closed and
  /// handed to the OS at least this often, which bounds what a SIGKILL can lose.
  double flush_interval_s = 1.0;
  /// [bytes] start a new file once this size is reached; 0 = never.
  std::uint64_t split_size_bytes = 0;
  /// [s] start a new file once its messages span this long; 0 = never.
  double split_duration_s = 0.0;
  /// Bounds of the DDS -> writer queue; a sample arriving at a full queue is dropped
  /// (and counted) rather than blocking Fast DDS.
  std::size_t queue_max_messages = 200000;
  std::uint64_t queue_max_bytes = std::uint64_t{512} * 1024 * 1024;
  /// "" = roverlink's DDS profile (DDS topic and type names, omgidl schemas, QoS keys
  /// of qos_metadata.hpp); "ros2" = what rosbag2 writes (ros2_profile.hpp).
  std::string profile;
  /// Live serving hook (not owned; must outlive the recorder); nullptr = none.
  SampleObserver* observer = nullptr;
  /// false: no continuous file (rover-bridge live; snapshot mode alone): discovery and
  /// readers, every sample to the observer and the snapshot memory.
  bool write_file = true;
  SnapshotOptions snapshot;
  /// Which DDS topics this participant may subscribe (its enclave's grant); empty =
  /// every topic. Any other is neither recorded nor watched (access control would
  /// refuse the reader).
  std::function<bool(const std::string&)> may_subscribe;
};

struct TopicStats {
  std::string topic;
  std::string type_name;
  bool has_schema = false;  ///< false = recorded schema-less (type unknown to the contract)
  std::string reliability;
  std::string durability;
  std::uint64_t received = 0;  ///< taken from DDS
  std::uint64_t messages = 0;  ///< written to the continuous file(s)
  std::uint64_t bytes = 0;     ///< [bytes] payload
  TopicLoss loss;              ///< so far (seq gaps: over the continuous files)
};

struct RecorderStats {
  std::uint64_t received = 0;  ///< samples taken from DDS
  std::uint64_t written = 0;   ///< messages written to MCAP
  std::uint64_t dropped = 0;   ///< lost at a full queue
  std::uint64_t payload_bytes = 0;
  std::uint64_t file_bytes = 0;        ///< [bytes] all files so far
  std::uint64_t queue_high_water = 0;  ///< most messages ever waiting
  std::size_t topics = 0;
  std::vector<std::string> files;
  std::vector<std::string> snapshots;  ///< snapshot files written so far
  std::uint64_t snapshot_dropped = 0;  ///< evicted from the snapshot memory inside its window
  std::uint64_t lost = 0;              ///< every topic's TopicLoss::Total()
  std::string error;  ///< first write error as text ("" = none); the recorder stops writing on one
};

class Recorder {
 public:
  /// Opens the first output file (and the snapshot directory, created if missing) and
  /// starts listening for writers (enabling the participant if it was created disabled,
  /// see CreateDisabledParticipant). The file's error ("cannot create <path>: ...") when
  /// it cannot be created, kInvalidArgument for a snapshot directory that cannot be,
  /// kUnavailable when the participant cannot be enabled.
  [[nodiscard]] static Result<std::unique_ptr<Recorder>> Create(dds::Participant& participant,
                                                                const RecorderOptions& options);
  /// Stops (as Stop()) if still running.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Deletes the readers, writes what is queued, closes the file. Idempotent. The first
  /// write error as the MCAP writer gave it (its code and message), ok if there was none.
  [[nodiscard]] mcap::Status Stop();

  /// Fires a snapshot now ("signal" with this reason); a no-op outside snapshot mode.
  /// Safe from any thread but a signal handler.
  void TriggerSnapshot(const std::string& reason);

  [[nodiscard]] RecorderStats Stats() const;
  [[nodiscard]] std::vector<TopicStats> Topics() const;
  /// True once a write error stopped the recording (see Stats().error).
  [[nodiscard]] bool Failed() const;

  struct Impl;

 private:
  explicit Recorder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// A participant like dds::Participant::Create makes, but not yet enabled: pass it to
/// Recorder::Create, which enables it once its discovery listener is attached (else a
/// writer discovered in between, on a busy host, would never be recorded).
[[nodiscard]] Result<std::unique_ptr<dds::Participant>> CreateDisabledParticipant(
    const dds::ParticipantOptions& options);

/// The path of split file `index` of `path`: "a/rec.mcap", 2 -> "a/rec_002.mcap".
[[nodiscard]] std::string SplitPath(const std::string& path, std::size_t index);

}  // namespace rover::record

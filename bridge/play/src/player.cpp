#include "rover/play/player.hpp"

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include <algorithm>
#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "rover/common/log.hpp"
#include "rover/dds/qos.hpp"
#include "rover/dds/raw_type.hpp"
#include "rover/dds/raw_writer.hpp"
#include "rover/mcap/reader.hpp"
#include "rover/record/qos_metadata.hpp"
#include "rover/record/ros2_profile.hpp"

namespace rover::play {
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
using topics::Durability;
using topics::Reliability;

struct Player::Impl {
  explicit Impl(dds::Participant& p) : participant(p) {}

  // A recorded topic's writer QoS: the recorded reliability and durability (through the
  // stack's mapping, rover/dds/qos.hpp), then what replay needs on top.
  static fdds::DataWriterQos PlaybackQos(const record::TopicDescription& d) {
    fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
    qos.reliability().kind = dds::ToFastDds(d.qos.reliability);
    // The player keeps nothing beyond its own lifetime: transient/persistent offered
    // as transient local still serves late joiners while it runs.
    const bool outlives_writer =
        d.qos.durability == Durability::kTransient || d.qos.durability == Durability::kPersistent;
    qos.durability().kind = dds::ToFastDds(outlives_writer ? Durability::kTransientLocal : d.qos.durability);
    if (d.qos.reliability == Reliability::kReliable) {
      // KEEP_ALL: a slow subscriber makes write() wait (up to max_blocking_time)
      // instead of losing samples, as a reliable original would have delivered them.
      qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      qos.resource_limits().max_instances = 64;
      qos.resource_limits().max_samples_per_instance = 10000;
      qos.resource_limits().max_samples = 64 * 10000;
      qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(5.0);
    } else {
      // Best effort: nothing is resent, so the newest sample per instance is all the
      // history a reader could use.
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = 1;
      qos.resource_limits().max_instances = 64;
      qos.resource_limits().max_samples_per_instance = 1;
      qos.resource_limits().max_samples = 64;
    }
    qos.resource_limits().allocated_samples = 64;
    // Payloads are allocated at their real size per sample: a raw topic's sizes are
    // whatever was recorded (RawType's own size is only nominal).
    qos.endpoint().history_memory_policy = rtps::DYNAMIC_RESERVE_MEMORY_MODE;
    return qos;
  }

  dds::Participant& participant;
  PlayerOptions options;
  mcap::Reader reader;
  std::map<std::uint16_t, std::unique_ptr<dds::RawWriter>> outputs;  // by channel id
  std::vector<PlayedTopic> topics;
  std::set<std::string> topic_names;
  mcap::Timestamp first_time = 0;  // [ns] log time where playback starts
  mcap::Timestamp last_time = 0;
  PlayerStats stats;
};

Result<std::unique_ptr<Player>> Player::Create(dds::Participant& participant, const PlayerOptions& options) {
  if (!(options.rate > 0.0)) return Status(StatusCode::kInvalidArgument, "--rate must be > 0");
  auto impl = std::make_unique<Impl>(participant);
  impl->options = options;
  const mcap::Status status = impl->reader.Open(options.input_path);
  if (!status.ok())
    return Status(status.code(), "cannot read " + options.input_path + ": " + status.ToString());
  if (!impl->reader.complete() && !options.allow_incomplete) {
    return Status(
        StatusCode::kTruncated,
        options.input_path + " is incomplete (" +
            (impl->reader.warnings().empty() ? std::string("no summary") : impl->reader.warnings().front()) +
            "); run `rover-bridge recover` on it first, or play it with --allow-incomplete");
  }
  for (const auto& w : impl->reader.warnings()) ROVER_LOG_WARN("{}: {}", options.input_path, w);

  const bool ros2_file = impl->reader.header().profile == record::kRos2Profile;
  for (const auto& [id, channel] : impl->reader.channels()) {
    // The ros2 profile (rosbag2, or record --profile ros2): ROS names, QoS as
    // offered_qos_profiles; the DDS names are ROS 2's mapping of them.
    const bool ros2 = ros2_file || channel.metadata.count(std::string(record::kOfferedQosKey)) > 0;
    const std::string dds_topic = ros2 ? record::DdsTopicName(channel.topic) : channel.topic;
    if (!options.filter.Accepts(channel.topic) && !options.filter.Accepts(dds_topic)) continue;
    if (options.may_publish && !options.may_publish(dds_topic)) {
      ROVER_LOG_WARN(
          "{}: not played, the enclave's grant does not allow publishing it (an enclave made "
          "with --also-publish {} may)",
          dds_topic, dds_topic);
      continue;
    }
    if (channel.message_encoding != "cdr") {
      ROVER_LOG_WARN("{}: message encoding '{}' is not cdr, skipped", channel.topic,
                     channel.message_encoding);
      continue;
    }
    std::optional<record::TopicDescription> description;
    if (ros2) {
      description = record::TopicDescription{};
      description->topic = dds_topic;
      ROVER_ASSIGN_OR_RETURN(description->qos, record::RecordedQos(channel.topic, channel.metadata));
      const auto schema = impl->reader.schemas().find(channel.schema_id);
      const auto type =
          schema != impl->reader.schemas().end() ? record::DdsTypeName(schema->second.name) : std::nullopt;
      if (!type) {
        ROVER_LOG_WARN("{}: no ROS type name (pkg/msg/Type) in its schema, skipped", channel.topic);
        continue;
      }
      description->type_name = *type;
      // Keyed or not is not in a ros2 recording: the contract's type knows.
      const auto known = dds::MakeKnownTypeSupport(*type);
      description->keyed = known != nullptr && known->m_isGetKeyDefined;
    } else {
      auto parsed = record::FromMetadata(channel.topic, channel.metadata);
      if (!parsed.ok()) return parsed.status();
      description = std::move(parsed).value();
    }
    if (description->type_name.empty()) {
      // Not recorded by rover-bridge: fall back to the schema name.
      const auto schema = impl->reader.schemas().find(channel.schema_id);
      if (schema == impl->reader.schemas().end()) {
        ROVER_LOG_WARN("{}: no type name in metadata and no schema, skipped", channel.topic);
        continue;
      }
      description->type_name = schema->second.name;
    }
    ROVER_ASSIGN_OR_RETURN(auto writer,
                           dds::RawWriter::Create(participant, dds_topic, description->type_name,
                                                  description->keyed, Impl::PlaybackQos(*description)));
    const bool exact_keys = writer->exact_keys();
    impl->outputs.emplace(id, std::move(writer));
    if (impl->topic_names.insert(dds_topic).second) {
      impl->topics.push_back(
          {dds_topic, description->type_name, record::ReliabilityName(description->qos.reliability),
           record::DurabilityName(description->qos.durability), description->keyed, exact_keys});
    }
  }
  if (impl->outputs.empty()) {
    return Status(StatusCode::kInvalidArgument,
                  "no channel of " + options.input_path + " is selected for playback");
  }
  const auto& stats = impl->reader.statistics();
  const auto offset_ns = static_cast<mcap::Timestamp>(std::max(0.0, options.start_offset_s) * 1e9);
  impl->first_time = stats.message_start_time + offset_ns;
  impl->last_time = std::max(stats.message_end_time, impl->first_time);
  return Result<std::unique_ptr<Player>>(std::unique_ptr<Player>(new Player(std::move(impl))));
}

Player::Player(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Player::~Player() = default;

const std::vector<PlayedTopic>& Player::topics() const { return impl_->topics; }

double Player::duration_s() const { return static_cast<double>(impl_->last_time - impl_->first_time) * 1e-9; }

PlayerStats Player::stats() const { return impl_->stats; }

mcap::Status Player::Run(const std::atomic<bool>& stop, const Progress& progress) {
  Impl& d = *impl_;
  using Clock = std::chrono::steady_clock;
  const auto run_start = Clock::now();
  if (d.options.wait_subscribers > 0) {
    const auto deadline = run_start + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(d.options.wait_timeout_s));
    const auto all_matched = [&d] {
      return std::all_of(d.outputs.begin(), d.outputs.end(), [&d](const auto& entry) {
        return entry.second->MatchedReaders() >= d.options.wait_subscribers;
      });
    };
    while (!all_matched() && !stop.load()) {
      if (Clock::now() > deadline) {
        return {mcap::StatusCode::kIoError,
                "subscribers did not match within " + std::to_string(d.options.wait_timeout_s) + " s"};
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  auto next_progress = Clock::now() + std::chrono::seconds(1);
  dds::RawSample sample;
  mcap::Status read_status;
  do {
    mcap::ReadMessagesOptions read_options;
    read_options.start_time = d.first_time;
    read_options.skip_corrupt_chunks = d.options.allow_incomplete;
    const auto pass_start = Clock::now();
    mcap::ReadMessagesStats read_stats;
    read_status = d.reader.ReadMessages(
        read_options,
        [&](const mcap::MessageView& view) {
          const auto it = d.outputs.find(view.channel.id);
          if (it == d.outputs.end()) return !stop.load();
          // Original spacing: the message goes out (log_time - first) / rate after the
          // pass started; sleep in short steps so a stop request is seen promptly.
          const double offset_s =
              static_cast<double>(view.message.log_time - d.first_time) * 1e-9 / d.options.rate;
          const auto due = pass_start + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(offset_s));
          while (!stop.load()) {
            const auto now = Clock::now();
            if (now >= due) break;
            std::this_thread::sleep_for(std::min<Clock::duration>(due - now, std::chrono::milliseconds(100)));
          }
          if (stop.load()) return false;
          sample.bytes.assign(view.message.data, view.message.data + view.message.data_size);
          if (it->second->Write(sample)) {
            ++d.stats.published;
          } else {
            ++d.stats.failed;
          }
          if (progress && Clock::now() >= next_progress) {
            d.stats.elapsed_s = std::chrono::duration<double>(Clock::now() - run_start).count();
            progress(d.stats);
            next_progress += std::chrono::seconds(1);
          }
          return true;
        },
        &read_stats);
    d.stats.skipped_chunks += read_stats.chunks_skipped;
    if (!read_status.ok()) break;
    if (!stop.load()) ++d.stats.loops;
  } while (d.options.loop && !stop.load());
  // Reliable subscribers get the tail before the writers go away.
  for (auto& [id, out] : d.outputs) (void)out->WaitForAcknowledgments(std::chrono::seconds(3));
  d.stats.elapsed_s = std::chrono::duration<double>(Clock::now() - run_start).count();
  return read_status;
}

}  // namespace rover::play

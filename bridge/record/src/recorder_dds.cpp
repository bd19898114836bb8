// The recorder's DDS side: writers discovered through the participant listener, one
// raw reader per accepted topic (created on the control thread), every sample taken
// into the writer thread's bounded queue.
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include "recorder_internal.hpp"
#include "rover/common/clock.hpp"
#include "rover/common/log.hpp"
#include "rover/dds/qos.hpp"
#include "rover/dds/raw_type.hpp"
#include "rover/idl/schemas.hpp"
#include "rover/idl/topics.hpp"

namespace rover::record {
using topics::Durability;
using topics::Reliability;

namespace {

// A Fast DDS timestamp in ns; 0 for an unset or pre-epoch one.
std::uint64_t NonNegative(std::int64_t ns) { return ns > 0 ? static_cast<std::uint64_t>(ns) : 0; }

// The reader asks for what the first writer offers: it matches that writer and any
// writer that offers at least as much (weaker ones are warned about in Subscribe).
fdds::DataReaderQos ReaderQosFor(const TopicQos& offered) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  qos.reliability().kind = dds::ToFastDds(offered.reliability);
  qos.durability().kind = dds::ToFastDds(offered.durability);
  // KEEP_ALL: a reliable writer is never told a sample was received before we took
  // it, so nothing is overwritten in the reader; the listener takes at once.
  qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
  qos.resource_limits().max_instances = 64;
  qos.resource_limits().max_samples_per_instance = 4096;
  qos.resource_limits().max_samples = 64 * 4096;
  qos.resource_limits().allocated_samples = 256;
  qos.endpoint().history_memory_policy = rtps::DYNAMIC_RESERVE_MEMORY_MODE;
  return qos;
}

}  // namespace

void Recorder::Impl::OnWriterDiscovered(const rtps::WriterProxyData& data) {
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

void Recorder::Impl::ControlLoop() {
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

void Recorder::Impl::Subscribe(const TopicDescription& description) {
  if (options.may_subscribe && !options.may_subscribe(description.topic)) {
    if (ignored_topics.insert(description.topic).second) {
      ROVER_LOG_INFO("not subscribing {}: the enclave's grant does not allow it", description.topic);
    }
    return;
  }
  // A topic the filter leaves out is still watched for snapshot triggers (never
  // written, never served live).
  const bool trigger_only = !options.filter.Accepts(description.topic);
  if (trigger_only && (detector == nullptr || !detector->Watches(description.topic))) {
    if (ignored_topics.insert(description.topic).second) {
      ROVER_LOG_INFO("not recording {} (filtered out)", description.topic);
    }
    return;
  }
  if (KnownTopic(description)) return;
  // The topic first, so that a type Fast DDS refuses leaves no trace (no topic index,
  // no OnTopic); RawReader::Create then finds it.
  if (participant.GetTopic(description.topic, new dds::RawType(description.type_name, description.keyed)) ==
      nullptr) {
    ROVER_LOG_ERROR("{}: cannot create the topic with type {}", description.topic, description.type_name);
    return;
  }
  auto state = std::make_unique<TopicState>();
  state->description = description;
  state->has_schema = idl::SchemaForType(description.type_name).has_value();
  state->latched = description.qos.durability != Durability::kVolatile;
  state->trigger_only = trigger_only;
  state->counting_seq = HasCountingSeq(description.type_name) && !topics::IsDecimatedCopy(description.topic);

  const auto index = static_cast<std::uint32_t>(topic_count.load());
  TopicState* raw_state = state.get();
  SampleObserver* const observer = trigger_only ? nullptr : options.observer;
  if (observer != nullptr) observer->OnTopic(index, description);
  {
    // Publish the state before the reader exists: its first callback may come at once.
    std::lock_guard<std::mutex> lock(topics_mutex);
    topics.push_back(std::move(state));
    topic_count.store(topics.size());
  }
  auto reader = dds::RawReader::Create(
      participant, description.topic, description.type_name, description.keyed, ReaderQosFor(description.qos),
      [this, raw_state, index](dds::RawSample& sample, const dds::RawSampleInfo& info) {
        OnSample(*raw_state, index, sample, info);
      },
      [observer, index](int writers) {
        if (observer != nullptr) observer->OnWriters(index, writers);
      },
      [raw_state](int count) { raw_state->dds_lost.fetch_add(static_cast<std::uint64_t>(count)); });
  if (!reader.ok()) {
    ROVER_LOG_ERROR("{}: cannot create a reader (type {})", description.topic, description.type_name);
    return;
  }
  raw_state->reader = std::move(reader).value();
  ROVER_LOG_INFO("{} {} [{}{}] {} {}", trigger_only ? "watching (snapshot triggers only)" : "recording",
                 description.topic, description.type_name, raw_state->has_schema ? "" : ", no schema",
                 ReliabilityName(description.qos.reliability), DurabilityName(description.qos.durability));
}

// Whether the topic has a reader already (a second writer of it): warns when that
// writer cannot match it.
bool Recorder::Impl::KnownTopic(const TopicDescription& description) const {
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
    return true;
  }
  return false;
}

void Recorder::Impl::OnSample(TopicState& state, std::uint32_t topic_index, dds::RawSample& sample,
                              const dds::RawSampleInfo& info) {
  received.fetch_add(1, std::memory_order_relaxed);
  state.received.fetch_add(1, std::memory_order_relaxed);
  Item item;
  item.topic_index = topic_index;
  const std::uint64_t reception = NonNegative(info.meta.reception_timestamp_ns);
  item.log_time =
      reception != 0 ? reception : static_cast<std::uint64_t>(rover::SystemClock::Instance().WallNs());
  item.publish_time = NonNegative(info.meta.source_timestamp_ns);
  item.instance = info.instance;
  if (options.observer != nullptr && !state.trigger_only) {
    options.observer->OnSample(topic_index, item.log_time, sample.bytes);
  }
  if (!Queued()) return;
  item.bytes = std::move(sample.bytes);
  sample.bytes.clear();
  const std::size_t size = item.bytes.size();
  {
    std::lock_guard<std::mutex> lock(queue_mutex);
    if (queue.size() >= options.queue_max_messages || queue_bytes + size > options.queue_max_bytes) {
      dropped.fetch_add(1, std::memory_order_relaxed);
      state.dropped.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    queue_bytes += size;
    queue.push_back(std::move(item));
    if (queue.size() > queue_high_water) queue_high_water = queue.size();
    // No wake-up per sample (a futex call and a context switch each, 10k/s at
    // 10 kHz): the writer polls every kWriterPollMs and is woken early only when a
    // batch has piled up.
    if (queue.size() != kWakeBatch) return;
  }
  queue_cv.notify_one();
}

}  // namespace rover::record

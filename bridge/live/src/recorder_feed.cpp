#include "rover/live/recorder_feed.hpp"

#include "rover/common/log.hpp"
#include "rover/idl/schemas.hpp"

namespace rover::live {

void RecorderFeed::Attach(Server* server) {
  std::lock_guard<std::mutex> lock(mutex_);
  server_ = server;
  for (std::uint32_t i = 0; i < topics_.size(); ++i) Update(i);
}

void RecorderFeed::OnTopic(std::uint32_t index, const record::TopicDescription& description) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (topics_.size() <= index) topics_.resize(index + 1);
  TopicEntry& entry = topics_[index];
  entry.channel.id = ChannelId(index);
  entry.channel.topic = description.topic;
  entry.channel.schema_name = description.type_name;
  if (const auto schema = idl::SchemaForType(description.type_name)) {
    entry.channel.schema = schema->text;
    entry.channel.schema_encoding = schema->encoding;
    entry.servable = true;
  } else {
    ROVER_LOG_WARN("live: {} has type {} which the contract does not define; not served (no schema)",
                   description.topic, description.type_name);
  }
  Update(index);
}

void RecorderFeed::OnWriters(std::uint32_t index, int writers) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (topics_.size() <= index) topics_.resize(index + 1);
  topics_[index].writers = writers;
  Update(index);
}

void RecorderFeed::Update(std::uint32_t index) {
  TopicEntry& entry = topics_[index];
  if (server_ == nullptr || !entry.servable) return;
  if (entry.writers > 0 && !entry.advertised) {
    server_->AddChannel(entry.channel);
    entry.advertised = true;
  } else if (entry.writers <= 0 && entry.advertised) {
    ROVER_LOG_INFO("live: {} has no writer any more; unadvertised", entry.channel.topic);
    server_->RemoveChannel(entry.channel.id);
    entry.advertised = false;
  }
}

void RecorderFeed::OnSample(std::uint32_t index, std::uint64_t log_time_ns,
                            const std::vector<std::byte>& bytes) {
  Server* server = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (index >= topics_.size() || !topics_[index].advertised) return;
    server = server_;
  }
  server->Broadcast(ChannelId(index), log_time_ns, bytes.data(), bytes.size());
}

}  // namespace rover::live

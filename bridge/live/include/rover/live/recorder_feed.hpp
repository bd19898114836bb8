#pragma once
// Connects the recorder's discovery and raw readers to the live server: every topic
// the recorder subscribes to (same --topic / --exclude filters) becomes a channel with
// the omgidl schema the recorder embeds, advertised while it has writers and
// unadvertised when the last one goes; every raw sample is broadcast as it arrives.
#include <cstdint>
#include <mutex>
#include <vector>

#include "rover/live/server.hpp"
#include "rover/record/recorder.hpp"

namespace rover::live {

class RecorderFeed final : public record::SampleObserver {
 public:
  /// The server must outlive the feed; call Attach() once it exists.
  RecorderFeed() = default;
  void Attach(Server* server);

  void OnTopic(std::uint32_t index, const record::TopicDescription& description) override;
  void OnWriters(std::uint32_t index, int writers) override;
  void OnSample(std::uint32_t index, std::uint64_t log_time_ns, const std::vector<std::byte>& bytes) override;

  /// Channel id of a recorder topic index (ids start at 1).
  [[nodiscard]] static std::uint32_t ChannelId(std::uint32_t index) { return index + 1; }

 private:
  struct TopicEntry {
    Channel channel;
    bool servable = false;  // has a schema
    bool advertised = false;
    int writers = 0;
  };
  void Update(std::uint32_t index);  // under mutex_

  std::mutex mutex_;
  Server* server_ = nullptr;
  std::vector<TopicEntry> topics_;
};

}  // namespace rover::live

#include "server_watch.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>

#include <algorithm>

#include "rover/common/log.hpp"

namespace rover::dds {

using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;

ServerWatch::ServerWatch(std::vector<Server> servers, double timeout_s)
    : servers_(std::move(servers)),
      present_(servers_.size(), false),
      start_(std::chrono::steady_clock::now()),
      timeout_(timeout_s) {
  thread_ = std::thread([this] { Run(); });
}

ServerWatch::~ServerWatch() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void ServerWatch::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* /*participant*/,
                                           ParticipantDiscoveryInfo&& info) {
  const auto& prefix = info.info.m_guid.guidPrefix;
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < servers_.size(); ++i) {
    if (servers_[i].prefix != prefix) continue;
    const double after_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (info.status == ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT && !present_[i]) {
      present_[i] = true;
      ever_ = true;
      ROVER_LOG_INFO("discovery server {} answered ({:.1f} s after the start)", servers_[i].name, after_s);
    } else if ((info.status == ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
                info.status == ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) &&
               present_[i]) {
      present_[i] = false;
      // Matched peers talk directly; only discovery of new peers needs the server.
      ROVER_LOG_WARN("lost discovery server {}: peers already matched keep talking, new ones wait for it",
                     servers_[i].name);
    }
  }
}

bool ServerWatch::answered() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ever_;
}

std::string ServerWatch::Silent() const {
  std::string names;
  for (std::size_t i = 0; i < servers_.size(); ++i) {
    if (!present_[i]) names += (names.empty() ? "" : ", ") + servers_[i].name;
  }
  return names;
}

void ServerWatch::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(timeout_);
  auto next = start_ + interval;
  bool warned_partial = false;
  while (!wake_.wait_until(lock, next, [this] { return stopping_; })) {
    const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const bool none = std::none_of(present_.begin(), present_.end(), [](bool p) { return p; });
    if (none) {
      ROVER_LOG_WARN(
          "no discovery server {} ({:.0f} s): {}; this participant discovers no peer until one does "
          "(is `fastdds discovery` running there, and reachable from this host?)",
          ever_ ? "answering any more" : "answered yet", waited_s, Silent());
    } else if (!warned_partial && !Silent().empty()) {
      // Redundant servers: one silent is worth saying once; the others carry discovery.
      ROVER_LOG_WARN("discovery server {} has not answered within {:.0f} s (another one did)", Silent(),
                     waited_s);
      warned_partial = true;
    }
    interval = std::min<std::chrono::steady_clock::duration>(interval * 2, std::chrono::seconds(60));
    next += interval;
  }
}

}  // namespace rover::dds

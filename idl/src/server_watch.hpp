#pragma once
// Whether a discovery client's servers answer (private to rover::dds). A client hears
// of no peer but through its servers, so a wrong address or a server that is down
// would otherwise be a silent wait: the watch is the participant's listener, marks
// each server when its announcement arrives (and when it is dropped), and a thread
// warns, naming the servers, once none has answered within the timeout, then again
// at growing intervals (up to a minute) while none does.
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/common/GuidPrefix_t.hpp>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rover::dds {

class ServerWatch final : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  struct Server {
    eprosima::fastrtps::rtps::GuidPrefix_t prefix;
    std::string name;  ///< "10.0.0.1:11811 (id 0)"
  };
  ServerWatch(std::vector<Server> servers, double timeout_s);
  ~ServerWatch() override;
  ServerWatch(const ServerWatch&) = delete;
  ServerWatch& operator=(const ServerWatch&) = delete;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant* participant,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  /// Whether any server has answered since the start.
  [[nodiscard]] bool answered() const;

 private:
  void Run();
  [[nodiscard]] std::string Silent() const;  // the servers not answering now; lock held

  std::vector<Server> servers_;
  std::vector<bool> present_;  // announced and not dropped since
  bool ever_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::duration<double> timeout_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace rover::dds

#pragma once
// What rover-link-emulator puts on the host (docs/LINKS.md): a tbf qdisc on the
// interface's root for the rate, and one rule in each of iptables' and ip6tables'
// OUTPUT chains handing the packets that leave through the interface to an NFQUEUE
// queue. Whatever Install added, the destructor removes, in reverse order; a failed
// Install removes what it had added before it returns.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "link_profile.hpp"
#include "rover/common/status.hpp"

namespace rover::link {

/// Runs a program found on PATH to completion, its output collected; kUnavailable when it
/// is not there or exits non-zero (its output in the message).
[[nodiscard]] Status RunTool(const std::vector<std::string>& argv);

/// The interface's MTU; kNotFound when there is no such interface.
[[nodiscard]] Result<int> InterfaceMtu(const std::string& interface);

class EgressHooks {
 public:
  /// The qdisc, then the rules (which need a queue bound already: --queue-bypass lets
  /// packets through while nothing reads the queue, e.g. after a SIGKILL).
  [[nodiscard]] static Result<std::unique_ptr<EgressHooks>> Install(const std::string& interface,
                                                                    const TbfSettings& tbf,
                                                                    std::uint16_t queue_num);
  ~EgressHooks();
  EgressHooks(const EgressHooks&) = delete;
  EgressHooks& operator=(const EgressHooks&) = delete;

  /// Removes everything (what the destructor does); a message per step that failed.
  std::vector<std::string> Remove();

 private:
  EgressHooks() = default;
  std::vector<std::vector<std::string>> undo_;  // commands, run last first
};

}  // namespace rover::link

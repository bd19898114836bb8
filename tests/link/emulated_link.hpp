#pragma once
// An emulated radio link for multi-host tests (docs/LINKS.md): rover-link-emulator run in
// a host of a NetnsHosts, emulating that host's egress (each direction of a link is
// emulated at its sender, so a two-host link needs one on each host: EmulateEveryHost).
//
//   NetnsHosts hosts(2);
//   std::string error;
//   auto links = EmulateEveryHost(hosts, LinkOptions("radio"), &error);  // waits for "link: ready"
//   ... traffic between hosts.Address(0) and hosts.Address(1) ...
//   CutAll(links, true);   // nothing gets through, either way, until
//   CutAll(links, false);
//   // the destructors stop the emulators: qdiscs and rules removed
//
// Skip with EmulatedLink::Unavailable() (not root, no namespaces, no NFQUEUE).
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "netns.hpp"
#include "process.hpp"

namespace rover::testing {

struct EmulatedLinkOptions {
  std::string profile = "radio";        ///< wifi, radio or cut (rover-link-emulator --profile)
  std::vector<std::string> extra_args;  ///< more flags, e.g. {"--loss", "0", "--delay-ms", "50"}
  std::uint64_t seed = 1;               ///< EmulateEveryHost gives host k seed + k
  std::string interface = "eth0";
  std::chrono::milliseconds ready_timeout{10000};
  std::string binary;  ///< empty: the build's rover-link-emulator
};

/// A profile and more flags, the rest as defaulted.
[[nodiscard]] EmulatedLinkOptions LinkOptions(const std::string& profile,
                                              std::vector<std::string> extra_args = {});

/// What rover-link-emulator printed when it stopped ("link: stopped: ...").
struct LinkCounts {
  bool parsed = false;  ///< false when the line was missing (the emulator killed or failed)
  int exit_code = -1;
  std::uint64_t passed = 0;
  std::uint64_t lost = 0;      ///< by the profile's loss
  std::uint64_t cut = 0;       ///< while cut
  double mean_delay_ms = 0.0;  ///< applied, release lateness included
  double mean_late_ms = 0.0;   ///< released after the scheduled time, on average
  double max_late_ms = 0.0;
  std::uint64_t overflows = 0;  ///< queue messages the kernel dropped
};

class EmulatedLink {
 public:
  /// "" when links can be emulated on this machine, else why not, for GTEST_SKIP: not
  /// root, no network namespaces, the emulator missing, or it failing to start (no
  /// NFQUEUE, no tbf). The first call starts one emulator in a namespace of its own to
  /// find out; later calls return that answer.
  [[nodiscard]] static std::string Unavailable();

  /// Starts the emulator in host k and waits for "link: ready". nullptr when it exited or
  /// timed out instead, with *error (if given) saying why (the last line it printed).
  [[nodiscard]] static std::unique_ptr<EmulatedLink> Start(const NetnsHosts& hosts, int k,
                                                           const EmulatedLinkOptions& options = {},
                                                           std::string* error = nullptr);
  /// Stop(): the qdisc and the rules are removed.
  ~EmulatedLink();
  EmulatedLink(const EmulatedLink&) = delete;
  EmulatedLink& operator=(const EmulatedLink&) = delete;

  /// Cuts (SIGUSR1) or restores (SIGUSR2) this host's egress, and waits for the
  /// emulator to say so; true at once when it is in that state already (a scheduled cut
  /// counts). False when it did not confirm within the timeout.
  bool Cut(bool cut, std::chrono::milliseconds timeout = std::chrono::milliseconds(3000));
  /// Whether the emulator last said "link: cut" (rather than "link: restored").
  [[nodiscard]] bool IsCut() const;
  /// Stops the emulator (SIGTERM; it tears down and prints its counters). Once: later
  /// calls return the same counts.
  LinkCounts Stop();

  [[nodiscard]] int host() const { return host_; }
  [[nodiscard]] Process& process() { return *process_; }
  [[nodiscard]] std::string LogTail() const { return process_->LogTail(); }

 private:
  EmulatedLink() = default;
  std::unique_ptr<Process> process_;
  int host_ = 0;
  std::optional<LinkCounts> counts_;
};

using EmulatedLinks = std::vector<std::unique_ptr<EmulatedLink>>;

/// One emulator on each host (host k with seed options.seed + k), so that every
/// direction between the hosts is emulated. Empty, with *error, when one did not start
/// (those started are stopped again).
[[nodiscard]] EmulatedLinks EmulateEveryHost(const NetnsHosts& hosts, const EmulatedLinkOptions& options = {},
                                             std::string* error = nullptr);

/// Cuts or restores every link (both directions when EmulateEveryHost made them);
/// true when each one confirmed.
bool CutAll(EmulatedLinks& links, bool cut);

/// The build's rover-link-emulator (for a test of its own command line).
[[nodiscard]] std::string LinkEmulatorBinary();

/// The counters of a "link: stopped: ..." line in `log`; parsed = false when none.
[[nodiscard]] LinkCounts ParseLinkCounts(const std::string& log);

}  // namespace rover::testing

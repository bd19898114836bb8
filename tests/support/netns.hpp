#pragma once
// Hosts on one machine for multi-host tests and benchmarks: N network namespaces, each
// with one interface (eth0, 10.213.<net>.<K+1>/24) on a bridge that lives in a switch
// namespace of its own, so nothing is added to the machine's own namespace and no
// packet leaves the namespaces made here. Names carry the process id and a per-process
// count ("rl<pid><letter>-h<K>", "...-sw"), so parallel runs never collide; the
// destructor deletes every namespace (the interfaces and the bridge go with them), and
// the constructor first removes what a crashed run (a process id no longer alive)
// left behind. Needs root; Skip() says why a test cannot run.
#include <string>
#include <vector>

namespace rover::testing {

class NetnsHosts {
 public:
  /// `hosts` namespaces on one bridge; ok() says whether everything was made, error() what failed.
  explicit NetnsHosts(int hosts);
  ~NetnsHosts();
  NetnsHosts(const NetnsHosts&) = delete;
  NetnsHosts& operator=(const NetnsHosts&) = delete;

  [[nodiscard]] bool ok() const { return error_.empty(); }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] int size() const { return static_cast<int>(names_.size()); }
  /// Host k's namespace name and its IPv4 address.
  [[nodiscard]] const std::string& Name(int k) const { return names_.at(static_cast<std::size_t>(k)); }
  [[nodiscard]] std::string Address(int k) const;
  /// An address on the hosts' subnet that no host has: for "nobody answers there".
  [[nodiscard]] std::string UnusedAddress() const;
  /// The prefix that runs a program in host k (ProcessOptions::netns_exec).
  [[nodiscard]] std::vector<std::string> ExecIn(int k) const;
  /// Host k's link up or down (its eth0): a cut cable.
  bool LinkUp(int k, bool up);
  /// Runs a shell command inside host k; its exit code (-1 if it did not run) and stdout.
  [[nodiscard]] std::pair<int, std::string> Run(int k, const std::string& command) const;
  /// Bytes host k's eth0 has sent and received so far (its interface counters).
  [[nodiscard]] std::pair<unsigned long long, unsigned long long> Bytes(int k) const;

  /// Why this machine cannot make namespaces ("" when it can): not root, or `ip netns`
  /// failing. For GTEST_SKIP.
  [[nodiscard]] static std::string Unavailable();

 private:
  bool Make(int hosts);
  std::string tag_;     // rl<pid><letter>
  std::string switch_;  // the bridge's namespace
  int net_ = 0;         // the third octet of the subnet
  std::vector<std::string> names_;
  std::string error_;
};

}  // namespace rover::testing

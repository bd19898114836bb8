#include "netns.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <regex>
#include <sstream>

#include "command.hpp"

namespace rover::testing {
namespace {

// Runs an `ip ...` command; "" on success, else the command and what it printed.
std::string Ip(const std::string& args) {
  const CommandResult r = RunCommand("ip " + args + " 2>&1");
  return r.exit_code == 0 ? "" : "ip " + args + ": " + r.output;
}

// Namespaces of runs whose process is gone (a crash or SIGKILL runs no destructor).
void RemoveStaleNamespaces() {
  const CommandResult list = RunCommand("ip netns list 2>/dev/null");
  std::istringstream lines(list.output);
  const std::regex ours(R"(^rl([0-9]+)[a-z]-(h[0-9]+|sw)$)");
  std::string line;
  while (std::getline(lines, line)) {
    const std::string name = line.substr(0, line.find(' '));
    std::smatch m;
    if (!std::regex_match(name, m, ours)) continue;
    const auto pid = static_cast<pid_t>(std::stol(m[1].str()));
    if (::kill(pid, 0) == -1 && errno == ESRCH) (void)Ip("netns del " + name);
  }
}

}  // namespace

NetnsHosts::NetnsHosts(int hosts) {
  static std::atomic<int> count{0};
  const int seq = count++;
  tag_ = "rl" + std::to_string(::getpid()) + static_cast<char>('a' + seq % 26);
  switch_ = tag_ + "-sw";
  net_ = static_cast<int>((::getpid() + seq) % 250) + 1;
  RemoveStaleNamespaces();
  if (!Make(hosts) && error_.empty()) error_ = "could not make the namespaces";
}

bool NetnsHosts::Make(int hosts) {
  // The bridge in a namespace of its own: the machine's namespace (its firewall, its
  // bridge netfilter settings) never sees these packets.
  for (const std::string& step : {"netns add " + switch_, "-n " + switch_ + " link set lo up",
                                  "-n " + switch_ + " link add br0 type bridge mcast_snooping 0",
                                  "-n " + switch_ + " link set br0 up"}) {
    error_ = Ip(step);
    if (!error_.empty()) return false;
  }
  for (int k = 0; k < hosts; ++k) {
    const std::string ns = tag_ + "-h" + std::to_string(k);
    const std::string port = "h" + std::to_string(k);
    error_ = Ip("netns add " + ns);
    if (!error_.empty()) return false;
    names_.push_back(ns);
    // Multicast needs a route: simple discovery announces on 239.255.0.1.
    for (const std::string& step :
         {"-n " + ns + " link set lo up",
          "-n " + switch_ + " link add " + port + " type veth peer name eth0 netns " + ns,
          "-n " + switch_ + " link set " + port + " master br0",
          "-n " + switch_ + " link set " + port + " up",
          "-n " + ns + " addr add " + Address(k) + "/24 dev eth0", "-n " + ns + " link set eth0 up",
          "-n " + ns + " route add 224.0.0.0/4 dev eth0"}) {
      error_ = Ip(step);
      if (!error_.empty()) return false;
    }
  }
  return true;
}

NetnsHosts::~NetnsHosts() {
  for (const auto& ns : names_) (void)Ip("netns del " + ns);
  (void)Ip("netns del " + switch_);
}

std::string NetnsHosts::Address(int k) const {
  return "10.213." + std::to_string(net_) + "." + std::to_string(k + 1);
}

std::string NetnsHosts::UnusedAddress() const { return "10.213." + std::to_string(net_) + ".254"; }

std::vector<std::string> NetnsHosts::ExecIn(int k) const { return {"ip", "netns", "exec", Name(k)}; }

bool NetnsHosts::LinkUp(int k, bool up) {
  return Ip("-n " + Name(k) + " link set eth0 " + (up ? "up" : "down")).empty();
}

std::pair<int, std::string> NetnsHosts::Run(int k, const std::string& command) const {
  const CommandResult r = RunCommand("ip netns exec " + Name(k) + " sh -c '" + command + "'");
  return {r.exit_code, r.output};
}

std::pair<unsigned long long, unsigned long long> NetnsHosts::Bytes(int k) const {
  const auto [code, out] =
      Run(k, "cat /sys/class/net/eth0/statistics/tx_bytes /sys/class/net/eth0/statistics/rx_bytes");
  std::istringstream in(out);
  unsigned long long tx = 0, rx = 0;
  if (code != 0 || !(in >> tx >> rx)) return {0, 0};
  return {tx, rx};
}

std::string NetnsHosts::Unavailable() {
  if (::geteuid() != 0) return "needs root for ip netns";
  const std::string probe = "rl" + std::to_string(::getpid()) + "z-probe";
  const std::string error = Ip("netns add " + probe);
  (void)Ip("netns del " + probe);
  return error.empty() ? "" : "ip netns does not work here: " + error;
}

}  // namespace rover::testing

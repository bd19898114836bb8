#include "rover/dds/discovery.hpp"

#include <arpa/inet.h>

#include <cstdio>

namespace rover::dds {
namespace {

Status BadEntry(const std::string& what, std::string_view entry, const std::string& why) {
  return Status(StatusCode::kInvalidArgument, what + ": '" + std::string(entry) +
                                                  "' is not a discovery server (" + why +
                                                  "; expected IPv4[:PORT], e.g. 10.0.0.1:11811)");
}

// One non-empty entry: IPv4[:PORT].
Result<DiscoveryServer> ParseEntry(std::string_view entry, int id, const std::string& what) {
  DiscoveryServer server;
  server.id = id;
  const std::size_t colon = entry.find(':');
  const std::string address(entry.substr(0, colon));
  in_addr parsed{};
  if (inet_pton(AF_INET, address.c_str(), &parsed) != 1) {
    return BadEntry(what, entry,
                    "the address must be IPv4 in dotted form; host names and IPv6 are not taken");
  }
  // A server cannot be reached on "any" address: Fast DDS reads 0.0.0.0 as this host.
  server.address = parsed.s_addr == 0 ? "127.0.0.1" : address;
  if (colon != std::string_view::npos) {
    const std::string_view port = entry.substr(colon + 1);
    long value = 0;
    bool digits = !port.empty() && port.size() <= 5;
    for (const char c : port) {
      digits = digits && c >= '0' && c <= '9';
      value = value * 10 + (c - '0');
    }
    if (!digits || value < 1 || value > 65535) return BadEntry(what, entry, "the port must be 1..65535");
    server.port = static_cast<std::uint16_t>(value);
  }
  return server;
}

}  // namespace

std::string DiscoveryServer::ToString() const {
  return address + ":" + std::to_string(port) + " (id " + std::to_string(id) + ")";
}

Result<std::vector<DiscoveryServer>> ParseDiscoveryServers(std::string_view text, char separator,
                                                           const std::string& what) {
  std::vector<DiscoveryServer> servers;
  int id = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(separator, start), text.size());
    const std::string_view entry = text.substr(start, end - start);
    if (!entry.empty()) {
      if (id >= kMaxDiscoveryServers) {
        return Status(StatusCode::kInvalidArgument,
                      what + ": more than " + std::to_string(kMaxDiscoveryServers) + " server positions");
      }
      ROVER_ASSIGN_OR_RETURN(DiscoveryServer server, ParseEntry(entry, id, what));
      servers.push_back(std::move(server));
    }
    ++id;
    start = end + 1;
  }
  return servers;
}

std::string DiscoveryServerGuidPrefix(int id) {
  char octet[3];
  std::snprintf(octet, sizeof(octet), "%02x", static_cast<unsigned>(id) & 0xffu);
  return std::string("44.53.") + octet + ".5f.45.50.52.4f.53.49.4d.41";
}

Result<DiscoveryServers> ResolveDiscoveryServers(const std::vector<std::string>& flag_values,
                                                 const EnvLookup& env) {
  DiscoveryServers out;
  const char* from_env = env("ROS_DISCOVERY_SERVER");
  const bool env_set = from_env != nullptr && *from_env != '\0';
  if (!flag_values.empty()) {
    std::string joined;
    for (const auto& value : flag_values) joined += (joined.empty() ? "" : ",") + value;
    ROVER_ASSIGN_OR_RETURN(out.servers, ParseDiscoveryServers(joined, ',', "--discovery-server"));
    out.source = "--discovery-server";
    if (env_set) out.note = "ROS_DISCOVERY_SERVER ignored: --discovery-server is given";
    return out;
  }
  if (env_set) {
    ROVER_ASSIGN_OR_RETURN(out.servers, ParseDiscoveryServers(from_env, ';', "ROS_DISCOVERY_SERVER"));
    if (!out.servers.empty()) out.source = "ROS_DISCOVERY_SERVER";
  }
  return out;
}

bool AllOnLoopback(const std::vector<DiscoveryServer>& servers) {
  for (const auto& s : servers) {
    if (s.address.rfind("127.", 0) != 0) return false;
  }
  return true;
}

std::string Describe(const std::vector<DiscoveryServer>& servers) {
  std::string text;
  for (const auto& s : servers) text += (text.empty() ? "" : ", ") + s.ToString();
  return text;
}

}  // namespace rover::dds

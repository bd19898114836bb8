#pragma once
// Fast DDS Discovery Server as a roverlink participant sees it: which servers to use
// (--discovery-server, else ROS_DISCOVERY_SERVER), parsed and checked before any
// participant exists, and the GUID prefix by which Fast DDS names server number N.
// No Fast DDS here: participant.cpp turns these values into its attributes.
// docs/DEPLOYMENT.md.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rover/common/status.hpp"
#include "rover/dds/security.hpp"  // EnvLookup

namespace rover::dds {

/// The port a server listens on when its entry names none (Fast DDS's and ROS 2's).
inline constexpr std::uint16_t kDefaultDiscoveryServerPort = 11811;
/// Server ids are one octet of the GUID prefix.
inline constexpr int kMaxDiscoveryServers = 256;

struct DiscoveryServer {
  int id = 0;           ///< its position in the list: the `-i` of `fastdds discovery`
  std::string address;  ///< IPv4, dotted quad
  std::uint16_t port = kDefaultDiscoveryServerPort;
  /// "10.0.0.1:11811 (id 0)", for messages.
  [[nodiscard]] std::string ToString() const;
  bool operator==(const DiscoveryServer& other) const {
    return id == other.id && address == other.address && port == other.port;
  }
};

/// How a participant takes part: a client hears only of the peers its own endpoints
/// match; a super client hears of every participant and endpoint (a recorder or a live
/// bridge, which subscribe to whatever they discover).
enum class DiscoveryRole { kClient, kSuperClient };

/// Parses a server list, entries separated by `separator` (';' in ROS_DISCOVERY_SERVER,
/// ',' on the command line). An entry is IPv4[:PORT] (port 11811 when left out; 0.0.0.0
/// means 127.0.0.1, as in Fast DDS); its position is the server's id, and an empty entry
/// skips an id (";10.0.0.2" is server 1 only). kInvalidArgument naming `what` and the
/// entry for anything else (host names, IPv6, a port outside 1..65535, more than 256
/// entries). An empty or all-empty list gives no servers.
[[nodiscard]] Result<std::vector<DiscoveryServer>> ParseDiscoveryServers(std::string_view text,
                                                                         char separator,
                                                                         const std::string& what);

/// Fast DDS's GUID prefix of server `id` (44.53.<id>.5f.45.50.52.4f.53.49.4d.41, the id
/// in hex): what `fastdds discovery -i <id>` announces and what its clients expect.
[[nodiscard]] std::string DiscoveryServerGuidPrefix(int id);

/// Why discovery servers and DDS Security do not go together here: Fast DDS 2.9.1 has
/// no secure discovery server (2.10.0 brought it), so a secured client never recognises
/// its server. docs/DEPLOYMENT.md "With DDS Security".
inline constexpr const char* kNoSecureDiscoveryServer =
    "Fast DDS 2.9 cannot secure a discovery server (its clients never recognise it): on a secured domain use "
    "simple discovery, with --network udp --interface ADDR --peer ADDR between hosts";

/// The servers a process uses and where they came from.
struct DiscoveryServers {
  std::vector<DiscoveryServer> servers;  ///< empty: simple (peer-to-peer) discovery
  std::string source;                    ///< "--discovery-server", "ROS_DISCOVERY_SERVER" or ""
  /// Set when ROS_DISCOVERY_SERVER is set but the flag wins: what to tell the user.
  std::string note;
};

/// The flag's list when given (entries may also come from a repeated flag, joined with
/// ','), else ROS_DISCOVERY_SERVER's. A malformed list is kInvalidArgument naming its
/// source.
[[nodiscard]] Result<DiscoveryServers> ResolveDiscoveryServers(const std::vector<std::string>& flag_values,
                                                               const EnvLookup& env);

/// Whether every server is on this host's loopback (127.0.0.0/8): the localhost
/// network can reach them; any other address needs UDP beyond 127.0.0.1.
[[nodiscard]] bool AllOnLoopback(const std::vector<DiscoveryServer>& servers);

/// "10.0.0.1:11811 (id 0), 10.0.0.2:11811 (id 1)".
[[nodiscard]] std::string Describe(const std::vector<DiscoveryServer>& servers);

}  // namespace rover::dds

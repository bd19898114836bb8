#pragma once
// The values of the DDS command-line options (rover/dds/cli.hpp adds the options
// themselves) and what they make of a participant. Without CLI11, so that code which
// only carries or uses the options does not compile it.
#include <string>
#include <vector>

#include "rover/dds/participant.hpp"

namespace rover::dds {

struct DdsCliOptions {
  int domain_id = -1;
  std::string network = "localhost";
  std::vector<std::string> interfaces;
  std::vector<std::string> peers;
  bool no_shm = false;
  std::string profile_file;
  std::string profile_name = "roverlink";
  std::string security_keystore;
  std::string security_enclave;
  /// Resolved from the two flags and the ROS 2 environment when the command line
  /// is parsed (AddDdsOptions' parse-complete check).
  SecurityOptions security;
  /// --discovery-server values as given (comma lists, the flag may repeat).
  std::vector<std::string> discovery_server;
  double discovery_timeout_s = 5.0;
  /// Resolved when the command line is parsed: the flag's servers, else
  /// ROS_DISCOVERY_SERVER's (rover/dds/discovery.hpp); empty = simple discovery.
  std::vector<DiscoveryServer> discovery_servers;
  /// Set by the program before it makes its participant: a recorder or live bridge is a
  /// super client (it takes every topic), everything else a client.
  DiscoveryRole discovery_role = DiscoveryRole::kClient;
};

inline ParticipantOptions ToParticipantOptions(const DdsCliOptions& o, const std::string& name) {
  ParticipantOptions p;
  p.domain_id = o.domain_id;
  p.name = name;
  p.shared_memory = !o.no_shm;
  p.security = o.security;
  p.discovery_servers = o.discovery_servers;
  p.discovery_role = o.discovery_role;
  p.discovery_timeout_s = o.discovery_timeout_s;
  if (!p.security.enabled() && !o.security_keystore.empty()) {
    // Filled in without a parse (e.g. from a config file): still secured, and
    // Participant::Create checks the enclave, so a mistake fails closed.
    p.security = {o.security_keystore, o.security_enclave};
  }
  if (!o.profile_file.empty()) {
    p.mode = NetworkMode::kProfile;
    p.profile_file = o.profile_file;
    p.profile_name = o.profile_name;
  } else if (o.network == "udp") {
    p.mode = NetworkMode::kNetwork;
    p.interfaces = o.interfaces;
    p.peers = o.peers;
  }
  return p;
}

}  // namespace rover::dds

#pragma once
// The small DDS layer every process uses: a participant built from a network
// profile, and typed RAII writers/readers (rover/dds/endpoint.hpp).
//
// Default profile: localhost only. Shared memory plus UDPv4 restricted to
// 127.0.0.1, with unicast discovery to 127.0.0.1 (loopback has no multicast), like
// ROS_LOCALHOST_ONLY=1: nothing leaves the machine. Real networks are explicit:
// a list of interface addresses to use and/or a list of discovery peers, or a
// Fast DDS XML profile file. Discovery is peer-to-peer (simple) unless discovery
// servers are given (rover/dds/discovery.hpp, docs/DEPLOYMENT.md).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rover/common/status.hpp"
#include "rover/dds/discovery.hpp"
#include "rover/dds/security.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
class Topic;
class TopicDataType;
class Publisher;
class Subscriber;
}  // namespace eprosima::fastdds::dds

namespace rover::dds {

enum class NetworkMode {
  kLocalhost,  ///< default: SHM + UDPv4 on 127.0.0.1, unicast discovery to 127.0.0.1
  kNetwork,    ///< UDPv4 on the given interfaces (all when empty), discovery to peers
  kProfile,    ///< everything from a Fast DDS XML profile file
};

struct ParticipantOptions {
  /// DDS domain id; -1 means "ROS_DOMAIN_ID from the environment, else 0".
  int domain_id = -1;
  std::string name = "roverlink";
  NetworkMode mode = NetworkMode::kLocalhost;
  /// kNetwork: IPv4 addresses of the interfaces to use (empty = all interfaces).
  std::vector<std::string> interfaces;
  /// kNetwork: IPv4 addresses of discovery peers (unicast). Empty = multicast discovery.
  std::vector<std::string> peers;
  /// Shared-memory transport (same-host peers). Off for tests that must prove the
  /// traffic crosses a network link.
  bool shared_memory = true;
  /// kProfile: XML file and the participant profile name in it.
  std::string profile_file;
  std::string profile_name;
  /// How many participant ids Fast DDS probes on each unicast peer (its default, 4,
  /// is too few when a test starts several processes on one host).
  uint32_t max_initial_peers_range = 32;
  /// UDP socket send/receive buffer size [bytes] (capped by the kernel's rmem_max/wmem_max).
  uint32_t socket_buffer_bytes = 1u << 20;
  /// Discovery lease: a peer that vanishes without saying goodbye is dropped after it.
  double lease_duration_s = 3.0;
  double announcement_period_s = 0.5;
  /// DDS Security (authentication, access control, encryption) from a keystore
  /// enclave; off when security.keystore is empty. Create() checks the enclave's
  /// files first and fails naming the file rather than start unsecured.
  SecurityOptions security;
  /// Fast DDS Discovery Servers: discovery through them (as a client) instead of
  /// peer-to-peer; empty = simple discovery. kLocalhost reaches only servers on
  /// 127.0.0.0/8; with a profile, the profile must leave discovery SIMPLE.
  std::vector<DiscoveryServer> discovery_servers;
  DiscoveryRole discovery_role = DiscoveryRole::kClient;
  /// With servers (the options' or a profile's): warn when none has answered after this
  /// long, then again at growing intervals while none does.
  double discovery_timeout_s = 5.0;
  /// > 0: a flow controller (kBulkFlowController, rover/dds/qos.hpp) that lets the
  /// writers made with BulkWriterQos send this many bytes per second, in packets of at
  /// most a fiftieth of it (one period of 20 ms); 0 = none.
  double bulk_limit_bytes_per_s = 0.0;
};

/// Resolves the domain id: an explicit value >= 0 wins, else $ROS_DOMAIN_ID, else 0.
/// kInvalidArgument naming the value for an id outside 0..232 or a non-numeric env value.
[[nodiscard]] Result<int> ResolveDomainId(int requested);

/// Whether participant profile `profile_name` in the Fast DDS XML file sets its own
/// discovery (a protocol other than SIMPLE): the command line then refuses
/// --discovery-server beside it. kInvalidArgument when the file or profile does not load.
[[nodiscard]] Result<bool> ProfileSetsDiscovery(const std::string& profile_file,
                                                const std::string& profile_name);

/// One DDS participant and its publisher/subscriber. Owns every entity created
/// through it; destruction deletes them in order (clean shutdown).
class ServerWatch;

class Participant {
 public:
  /// Creates the participant, or the reason there is none: kInvalidArgument for a bad
  /// domain id, address or profile file, the enclave check's code ("security: ...") for
  /// unusable credentials, kUnavailable when Fast DDS refuses.
  [[nodiscard]] static Result<std::unique_ptr<Participant>> Create(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  [[nodiscard]] int domain_id() const { return domain_id_; }
  /// When this participant's credentials expire (expires_unix_s 0 when unsecured):
  /// what a process's CredentialsWatch watches.
  [[nodiscard]] const CredentialsLifetime& credentials() const { return credentials_; }
  /// Whether a discovery server has answered since the start; true with simple discovery.
  [[nodiscard]] bool discovery_server_answered() const;
  /// The participant's own listener, which tracks the servers (nullptr with simple
  /// discovery): code that sets another listener on native() forwards
  /// on_participant_discovery to it, and puts it back when done.
  [[nodiscard]] eprosima::fastdds::dds::DomainParticipantListener* listener() const;
  /// The servers this participant is a client of ("10.0.0.1:11811 (id 0), ..."), "" with
  /// simple discovery: for messages.
  [[nodiscard]] const std::string& discovery_servers() const { return discovery_servers_; }
  [[nodiscard]] eprosima::fastdds::dds::DomainParticipant* native() const { return participant_; }
  [[nodiscard]] eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  [[nodiscard]] eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }

  /// Finds or creates the topic; registers the type (ownership of `type` passes to
  /// the participant when it is newly registered, else it is deleted). nullptr on failure.
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& topic_name,
                                          eprosima::fastdds::dds::TopicDataType* type);

 private:
  Participant();
  int domain_id_ = 0;
  std::string discovery_servers_;
  std::unique_ptr<ServerWatch> watch_;  // the participant's listener: outlives it
  CredentialsLifetime credentials_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

}  // namespace rover::dds

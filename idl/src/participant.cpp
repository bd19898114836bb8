#include "rover/dds/participant.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <arpa/inet.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>

#include "rover/common/log.hpp"
#include "rover/dds/qos.hpp"
#include "rover/security/keystore.hpp"
#include "server_watch.hpp"

namespace rover::dds {
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

bool IsIpv4(const std::string& text) {
  in_addr addr{};
  return inet_pton(AF_INET, text.c_str(), &addr) == 1;
}

Locator_t UdpLocator(const std::string& address) {
  Locator_t locator;
  locator.kind = LOCATOR_KIND_UDPv4;
  IPLocator::setIPv4(locator, address);
  // Port 0: Fast DDS fills in the well-known ports of the domain for each
  // participant id it probes (maxInitialPeersRange of them).
  return locator;
}

Status BuildQos(const ParticipantOptions& options, fdds::DomainParticipantQos* qos) {
  qos->name(options.name);
  auto& builtin = qos->wire_protocol().builtin;
  builtin.discovery_config.leaseDuration = eprosima::fastrtps::Duration_t(options.lease_duration_s);
  builtin.discovery_config.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(options.announcement_period_s);

  auto& transport = qos->transport();
  transport.use_builtin_transports = false;
  if (options.shared_memory) {
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  }
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->maxInitialPeersRange = options.max_initial_peers_range;
  // The kernel default (212 KiB) overflows when a recorder takes 10 kHz of state;
  // the kernel caps this at net.core.rmem_max / wmem_max.
  udp->receiveBufferSize = options.socket_buffer_bytes;
  udp->sendBufferSize = options.socket_buffer_bytes;

  const bool servers = !options.discovery_servers.empty();
  if (options.mode == NetworkMode::kLocalhost) {
    if (servers && !AllOnLoopback(options.discovery_servers)) {
      return Status(StatusCode::kInvalidArgument, "discovery server " + Describe(options.discovery_servers) +
                                                      " is not on 127.0.0.0/8: the localhost network cannot "
                                                      "reach it (use --network udp)");
    }
    // Bind and send on loopback only; discover peers by unicast on 127.0.0.1 (or
    // through the servers, also there).
    udp->interfaceWhiteList.emplace_back("127.0.0.1");
    if (!servers) builtin.initialPeersList.push_back(UdpLocator("127.0.0.1"));
    // Discovery traffic on UDP loopback only (no multicast locators at all). User
    // data keeps Fast DDS's defaults: shared memory between local processes, UDP on
    // the allowed interface (127.0.0.1) otherwise.
    builtin.metatrafficUnicastLocatorList.push_back(UdpLocator("127.0.0.1"));
  } else {
    for (const auto& address : options.interfaces) {
      if (!IsIpv4(address)) {
        return Status(StatusCode::kInvalidArgument,
                      "invalid interface address '" + address + "' (expected IPv4, e.g. 10.0.0.2)");
      }
      udp->interfaceWhiteList.push_back(address);
    }
    for (const auto& peer : options.peers) {
      if (!IsIpv4(peer)) {
        return Status(StatusCode::kInvalidArgument,
                      "invalid discovery peer '" + peer + "' (expected IPv4, e.g. 10.0.0.1)");
      }
      builtin.initialPeersList.push_back(UdpLocator(peer));
    }
    if ((!options.peers.empty() || servers) && options.interfaces.size() == 1) {
      // Unicast-only discovery on one interface: listen there, no multicast.
      builtin.metatrafficUnicastLocatorList.push_back(UdpLocator(options.interfaces.front()));
      qos->wire_protocol().default_unicast_locator_list.push_back(UdpLocator(options.interfaces.front()));
    } else if (servers) {
      // A client needs no multicast: its servers answer on the unicast locators it
      // announces, here every allowed interface (the "any" address, which Fast DDS
      // expands), so a server on loopback and one across a link both reach it.
      builtin.metatrafficUnicastLocatorList.push_back(UdpLocator("0.0.0.0"));
    }
  }
  transport.user_transports.push_back(udp);
  return Status::Ok();
}

/// Makes the participant a client (or super client) of the options' servers, each
/// named by Fast DDS's GUID prefix for its id and reached on its UDP address. The
/// discovery protocol is then not SIMPLE, so Fast DDS does not apply
/// ROS_DISCOVERY_SERVER on top (it does so only for SIMPLE participants): the list
/// the options carry is the one used.
void AddDiscoveryServers(const ParticipantOptions& options, fdds::DomainParticipantQos* qos) {
  auto& config = qos->wire_protocol().builtin.discovery_config;
  config.discoveryProtocol = options.discovery_role == DiscoveryRole::kSuperClient
                                 ? DiscoveryProtocol_t::SUPER_CLIENT
                                 : DiscoveryProtocol_t::CLIENT;
  config.m_DiscoveryServers.clear();
  for (const auto& server : options.discovery_servers) {
    eprosima::fastdds::rtps::RemoteServerAttributes remote;
    remote.ReadguidPrefix(DiscoveryServerGuidPrefix(server.id).c_str());
    Locator_t locator = UdpLocator(server.address);
    locator.port = server.port;
    remote.metatrafficUnicastLocatorList.push_back(locator);
    config.m_DiscoveryServers.push_back(remote);
  }
}

/// A profile participant and the options' servers: the servers apply to a profile that
/// leaves discovery SIMPLE; a profile with its own discovery keeps it (the command line
/// refuses --discovery-server beside it), except that a recorder's plain CLIENT becomes
/// a SUPER_CLIENT, without which it would hear of no topic.
Status ApplyDiscoveryToProfile(const ParticipantOptions& options, fdds::DomainParticipantQos* qos) {
  auto& protocol = qos->wire_protocol().builtin.discovery_config.discoveryProtocol;
  if (protocol == DiscoveryProtocol_t::SIMPLE) {
    if (!options.discovery_servers.empty()) AddDiscoveryServers(options, qos);
    return Status::Ok();
  }
  if (!options.discovery_servers.empty()) {
    return Status(StatusCode::kInvalidArgument, "profile '" + options.profile_name + "' in '" +
                                                    options.profile_file +
                                                    "' sets its own discovery: give the servers there only");
  }
  if (protocol == DiscoveryProtocol_t::CLIENT && options.discovery_role == DiscoveryRole::kSuperClient) {
    ROVER_LOG_INFO("profile '{}': CLIENT discovery made SUPER_CLIENT (this participant takes every topic)",
                   options.profile_name);
    protocol = DiscoveryProtocol_t::SUPER_CLIENT;
  }
  return Status::Ok();
}

/// The DDS Security plugin properties for one enclave (file: URIs into the
/// keystore, "file://" + absolute path: Fast DDS accepts no other form).
void AddSecurityProperties(const SecurityOptions& security, fdds::DomainParticipantQos* qos) {
  const auto f = rover::security::EnclavePaths(security.keystore, security.enclave);
  const auto uri = [](const std::string& path) {
    std::error_code ec;
    const auto absolute = std::filesystem::absolute(path, ec);
    return "file://" + (ec ? path : absolute.lexically_normal().string());
  };
  auto& props = qos->properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.identity_ca));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.cert));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.key));
  // The identity CA's revocations (the enclave check requires the file): Fast DDS then
  // checks every peer's certificate against it.
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_crl", uri(f.crl));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.permissions_ca));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  // The participant name travels in clear text in every discovery announcement
  // (SPDP is never encrypted, DDS Security 1.1 sec. 7.4.1.3): a secured participant
  // announces only its enclave, not the operator or vehicle id in its name.
  qos->name("roverlink/" + security.enclave);
}

Status LoadProfile(const std::string& file, const std::string& name, fdds::DomainParticipantQos* qos) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
    return Status(StatusCode::kInvalidArgument, "cannot load DDS profile file '" + file + "'");
  }
  if (factory->get_participant_qos_from_profile(name, *qos) != ReturnCode_t::RETCODE_OK) {
    return Status(StatusCode::kInvalidArgument, "no participant profile '" + name + "' in '" + file + "'");
  }
  return Status::Ok();
}

/// The bulk writers' flow controller: a period of 20 ms (a packet of bytes_per_s / 50 at
/// most: 500 bytes at 200 kbit/s, a few ms on a 500 kbit/s radio), FIFO among them.
void AddBulkFlowController(double bytes_per_s, fdds::DomainParticipantQos* qos) {
  constexpr uint64_t kPeriodMs = 20;
  auto controller = std::make_shared<eprosima::fastdds::rtps::FlowControllerDescriptor>();
  controller->name = kBulkFlowController;
  controller->scheduler = eprosima::fastdds::rtps::FlowControllerSchedulerPolicy::FIFO;
  controller->period_ms = kPeriodMs;
  controller->max_bytes_per_period =
      std::max<int32_t>(200, static_cast<int32_t>(bytes_per_s * static_cast<double>(kPeriodMs) * 1e-3));
  qos->flow_controllers().push_back(controller);
}

/// The participant's QoS: from the profile or built from the options, then security.
Result<fdds::DomainParticipantQos> MakeQos(const ParticipantOptions& options) {
  fdds::DomainParticipantQos qos = fdds::PARTICIPANT_QOS_DEFAULT;
  if (options.mode == NetworkMode::kProfile) {
    ROVER_RETURN_IF_ERROR(LoadProfile(options.profile_file, options.profile_name, &qos));
    ROVER_RETURN_IF_ERROR(ApplyDiscoveryToProfile(options, &qos));
  } else {
    ROVER_RETURN_IF_ERROR(BuildQos(options, &qos));
    if (!options.discovery_servers.empty()) AddDiscoveryServers(options, &qos);
  }
  if (options.security.enabled()) AddSecurityProperties(options.security, &qos);
  if (options.bulk_limit_bytes_per_s > 0.0) AddBulkFlowController(options.bulk_limit_bytes_per_s, &qos);
  return qos;
}

/// What the watch looks for: each server the QoS names (the options' or a profile's),
/// by GUID prefix, named by its first locator and, for Fast DDS's default prefixes, id.
std::vector<ServerWatch::Server> WatchedServers(const fdds::DomainParticipantQos& qos) {
  std::vector<ServerWatch::Server> watched;
  for (const auto& remote : qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers) {
    ServerWatch::Server server{remote.guidPrefix, "?"};
    if (!remote.metatrafficUnicastLocatorList.empty()) {
      const Locator_t& locator = *remote.metatrafficUnicastLocatorList.begin();
      server.name = IPLocator::ip_to_string(locator) + ":" + std::to_string(locator.port);
    }
    for (int id = 0; id < kMaxDiscoveryServers; ++id) {
      eprosima::fastrtps::rtps::GuidPrefix_t prefix;
      if (eprosima::fastdds::rtps::get_server_client_default_guidPrefix(id, prefix) &&
          prefix == remote.guidPrefix) {
        server.name += " (id " + std::to_string(id) + ")";
        break;
      }
    }
    watched.push_back(std::move(server));
  }
  return watched;
}

}  // namespace

Result<int> ResolveDomainId(int requested) {
  int id = requested;
  if (id < 0) {
    const char* env = std::getenv("ROS_DOMAIN_ID");
    if (env == nullptr || *env == '\0') return 0;
    char* end = nullptr;
    errno = 0;
    const long parsed = std::strtol(env, &end, 10);
    if (errno != 0 || end == env || *end != '\0') {
      return Status(StatusCode::kInvalidArgument, std::string("ROS_DOMAIN_ID='") + env + "' is not a number");
    }
    id = static_cast<int>(parsed);
  }
  // Fast DDS's port mapping (7400 + 250 * domain + ...) stays below 65535 up to 232.
  if (id < 0 || id > 232) {
    return Status(StatusCode::kInvalidArgument, "domain id " + std::to_string(id) + " out of range 0..232");
  }
  return id;
}

Result<bool> ProfileSetsDiscovery(const std::string& profile_file, const std::string& profile_name) {
  fdds::DomainParticipantQos qos;
  ROVER_RETURN_IF_ERROR(LoadProfile(profile_file, profile_name, &qos));
  return qos.wire_protocol().builtin.discovery_config.discoveryProtocol != DiscoveryProtocol_t::SIMPLE;
}

Result<std::unique_ptr<Participant>> Participant::Create(const ParticipantOptions& options) {
  const Result<int> domain = ResolveDomainId(options.domain_id);
  if (!domain.ok()) return domain.status();

  if (options.security.enabled()) {
    const Status status = CheckEnclave(options.security, static_cast<int64_t>(std::time(nullptr)));
    if (!status.ok()) return Annotate(status, "security");
  }
  auto lifetime = ReadCredentialsLifetime(options.security, static_cast<int64_t>(std::time(nullptr)));
  if (!lifetime.ok()) return Annotate(lifetime.status(), "security");

  if (options.security.enabled() && !options.discovery_servers.empty()) {
    return Status(StatusCode::kInvalidArgument, kNoSecureDiscoveryServer);
  }
  auto qos = MakeQos(options);
  if (!qos.ok()) return qos.status();
  std::unique_ptr<Participant> self(new Participant());
  self->credentials_ = std::move(lifetime).value();
  self->domain_id_ = *domain;
  std::vector<ServerWatch::Server> watched = WatchedServers(*qos);
  for (const auto& server : watched) {
    self->discovery_servers_ += (self->discovery_servers_.empty() ? "" : ", ") + server.name;
  }
  if (!watched.empty())
    self->watch_ = std::make_unique<ServerWatch>(std::move(watched), options.discovery_timeout_s);
  // The watch's callbacks are discovery callbacks, which no status mask gates.
  self->participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(*domain), *qos, self->watch_.get(), fdds::StatusMask::none());
  if (self->participant_ == nullptr) {
    const std::string what = options.mode == NetworkMode::kProfile
                                 ? "from profile '" + options.profile_name + "'"
                                 : "on domain " + std::to_string(*domain);
    return Status(StatusCode::kUnavailable,
                  "Fast DDS could not create a participant " + what +
                      (options.security.enabled() ? " with security (see its log above)" : ""));
  }
  self->publisher_ = self->participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  self->subscriber_ = self->participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (self->publisher_ == nullptr || self->subscriber_ == nullptr) {
    return Status(StatusCode::kUnavailable, "Fast DDS could not create a publisher/subscriber");
  }
  ROVER_LOG_DEBUG("participant '{}' on domain {}", options.name, *domain);
  if (!self->discovery_servers_.empty()) {
    ROVER_LOG_INFO(
        "discovery through server {} as a {}", self->discovery_servers_,
        qos->wire_protocol().builtin.discovery_config.discoveryProtocol == DiscoveryProtocol_t::SUPER_CLIENT
            ? "super client"
            : "client");
  }
  return Result<std::unique_ptr<Participant>>(std::move(self));
}

Participant::Participant() = default;

bool Participant::discovery_server_answered() const { return watch_ == nullptr || watch_->answered(); }

fdds::DomainParticipantListener* Participant::listener() const { return watch_.get(); }

Participant::~Participant() {
  if (participant_ == nullptr) return;
  // Writers and readers are owned by their RAII wrappers, which must be destroyed
  // first; anything left is removed here so the participant can go.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::GetTopic(const std::string& topic_name, fdds::TopicDataType* type) {
  fdds::TypeSupport support(type);  // owns `type` from here on
  const std::string& type_name = support.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) return nullptr;
  }
  if (auto* existing = dynamic_cast<fdds::Topic*>(participant_->lookup_topicdescription(topic_name))) {
    return existing;
  }
  return participant_->create_topic(topic_name, type_name, fdds::TOPIC_QOS_DEFAULT);
}

}  // namespace rover::dds

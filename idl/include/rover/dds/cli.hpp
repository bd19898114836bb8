#pragma once
// The DDS command-line options every roverlink process shares, so that
// `--domain`, `--network`, `--interface`, `--peer`, `--no-shm`, `--dds-profile`,
// `--discovery-server` and `--security-keystore`/`--security-enclave` mean the same
// everywhere. Header-only (CLI11);
// the values they fill and their translation are rover/dds/cli_options.hpp.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rover/common/cli_config.hpp"
#include "rover/common/file.hpp"
#include "rover/dds/cli_options.hpp"

namespace rover::dds {

/// The discovery servers from --discovery-server, else ROS_DISCOVERY_SERVER, checked
/// against the other DDS options (part of AddDdsOptions' parse-complete check; throws
/// CLI's ValidationError, exit 2). A server off loopback needs UDP beyond 127.0.0.1:
/// --network defaults to udp then, and an explicit --network localhost is refused.
/// Beside a profile that sets its own discovery the flag is refused and the variable
/// ignored, with a warning (Fast DDS ignores it there too).
inline void ResolveDiscoveryOptions(DdsCliOptions* o, const CLI::Option* network, const EnvLookup& env) {
  const Result<DiscoveryServers> resolved = ResolveDiscoveryServers(o->discovery_server, env);
  if (!resolved.ok()) throw CLI::ValidationError("discovery server", resolved.status().message());
  if (!resolved->note.empty()) std::fprintf(stderr, "warning: %s\n", resolved->note.c_str());
  o->discovery_servers = resolved->servers;
  if (o->discovery_servers.empty()) return;
  const std::string& source = resolved->source;
  if (!o->profile_file.empty()) {
    const Result<bool> own = ProfileSetsDiscovery(o->profile_file, o->profile_name);
    if (!own.ok()) throw CLI::ValidationError("--dds-profile", own.status().message());
    if (!*own) return;
    if (source == "--discovery-server") {
      throw CLI::ValidationError("--discovery-server",
                                 "profile '" + o->profile_name + "' in " + o->profile_file +
                                     " sets its own discovery: give the servers in one place");
    }
    std::fprintf(stderr, "warning: ROS_DISCOVERY_SERVER ignored: profile '%s' sets its own discovery\n",
                 o->profile_name.c_str());
    o->discovery_servers.clear();
    return;
  }
  if (!o->peers.empty()) {
    throw CLI::ValidationError("--peer", "is for simple discovery; with discovery servers (" + source +
                                             ") the servers are the only peers");
  }
  if (AllOnLoopback(o->discovery_servers)) return;
  if (network->count() > 0 && o->network == "localhost") {
    throw CLI::ValidationError("--network localhost", "cannot reach discovery server " +
                                                          Describe(o->discovery_servers) + " (" + source +
                                                          "): use --network udp or leave --network out");
  }
  o->network = "udp";
}

inline void AddDdsOptions(CLI::App& app, DdsCliOptions* o) {
  app.add_option("--domain", o->domain_id, "DDS domain id (default: $ROS_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232))
      ->group("DDS");
  CLI::Option* network = app.add_option("--network", o->network,
                                        "localhost: shared memory + UDP on 127.0.0.1 only (default); "
                                        "udp: UDPv4 on --interface addresses with --peer discovery")
                             ->check(CLI::IsMember({"localhost", "udp"}))
                             ->group("DDS");
  CLI::Option* interface =
      app.add_option("--interface", o->interfaces,
                     "with --network udp: IPv4 address of an interface to use (repeatable)")
          ->group("DDS");
  CLI::Option* peer =
      app.add_option("--peer", o->peers, "with --network udp: IPv4 address of a discovery peer (repeatable)")
          ->group("DDS");
  CLI::Option* no_shm =
      app.add_flag("--no-shm", o->no_shm, "disable the shared-memory transport")->group("DDS");
  // A profile sets the transports itself: the options that would choose them instead
  // would do nothing beside it, so giving both is a usage error, as is a profile name
  // without a profile.
  CLI::Option* profile =
      app.add_option("--dds-profile", o->profile_file,
                     "Fast DDS XML profile file: its transports replace --network, --interface, --peer, "
                     "--no-shm")
          ->check(CLI::ExistingFile)
          ->excludes(network)
          ->excludes(interface)
          ->excludes(peer)
          ->excludes(no_shm)
          ->group("DDS");
  app.add_option("--dds-profile-name", o->profile_name, "participant profile name in --dds-profile")
      ->needs(profile)
      ->group("DDS");
  app.add_option(
         "--discovery-server", o->discovery_server,
         "ADDR:PORT[,ADDR:PORT...]: discover through Fast DDS Discovery Servers (`fastdds discovery`; "
         "position = server id, an empty entry skips one) instead of peer-to-peer "
         "(default: $ROS_DISCOVERY_SERVER, ';'-separated)")
      ->group("DDS");
  app.add_option("--discovery-timeout", o->discovery_timeout_s,
                 "[s] with discovery servers: warn when none has answered after this long")
      ->check(CLI::Range(0.1, 3600.0))
      ->group("DDS");
  CLI::Option* keystore =
      app.add_option("--security-keystore", o->security_keystore,
                     "DDS Security keystore directory (rover-keystore init); turns security on "
                     "(default: $ROS_SECURITY_KEYSTORE when ROS_SECURITY_ENABLE=true)")
          ->group("Security");
  CLI::Option* enclave = app.add_option("--security-enclave", o->security_enclave,
                                        "enclave in the keystore whose identity and permissions to use "
                                        "(default: $ROS_SECURITY_ENCLAVE_OVERRIDE)")
                             ->group("Security");
  // --interface and --peer are checked when parsing completes (they depend on
  // --network's value), and so is security, before any participant exists: a
  // missing, unreadable, mis-signed or expired file is then a usage/configuration
  // error (exit 2) that names the file; Fast DDS's own refusal later is vague.
  // (This takes the app's parse-complete callback: a main must not set its own.)
  app.parse_complete_callback([o, network, keystore, enclave] {
    const EnvLookup env = [](const char* name) -> const char* { return std::getenv(name); };
    // First: servers off loopback choose --network udp, which --interface needs.
    ResolveDiscoveryOptions(o, network, env);
    if (o->network != "udp" && (!o->interfaces.empty() || !o->peers.empty())) {
      throw CLI::ValidationError(!o->interfaces.empty() ? "--interface" : "--peer",
                                 "applies only with --network udp (the default, localhost, uses 127.0.0.1)");
    }
    // An empty value never turns security off (a script's unset variable).
    for (const auto& [option, value] :
         {std::pair{keystore, &o->security_keystore}, std::pair{enclave, &o->security_enclave}}) {
      if (option->count() > 0 && value->empty()) {
        throw CLI::ValidationError(option->get_name(), "is empty: give a value or leave the option out");
      }
    }
    if (!o->profile_file.empty()) {
      const Result<std::string> xml = ReadFile(o->profile_file);
      const Status clean = xml.ok() ? CheckProfileHasNoSecurity(*xml, o->profile_file) : xml.status();
      if (!clean.ok()) throw CLI::ValidationError("--dds-profile", clean.message());
    }
    Status status = ResolveSecurityOptions(o->security_keystore, o->security_enclave, env, &o->security);
    if (status.ok() && o->security.enabled()) {
      status = CheckEnclave(o->security, static_cast<int64_t>(std::time(nullptr)));
    }
    if (!status.ok()) throw CLI::ValidationError("security", status.message());
    if (o->security.enabled() && !o->discovery_servers.empty()) {
      throw CLI::ValidationError("discovery server", kNoSecureDiscoveryServer);
    }
    if (const std::string warning = UnusedSecurityEnvironment(o->security, env); !warning.empty()) {
      std::fprintf(stderr, "warning: %s\n", warning.c_str());
    }
  });
}

/// The value of --config before the real parse (rover/common/cli_config.hpp).
inline std::string PreParseConfigPath(int argc, char** argv) { return cli::PreParseConfigPath(argc, argv); }

/// CLI11's parse with the project's exit codes (rover::cli::ParseFlags): 0 after --help,
/// 2 on a usage error, -1 = go on.
inline int ParseCommandLine(CLI::App& app, int argc, char** argv) {
  const std::optional<int> code = cli::ParseFlags(app, argc, argv);
  return code ? *code : -1;
}

}  // namespace rover::dds

#pragma once
// What every rover-bridge subcommand that talks DDS does before it runs: make its
// participant from the shared DDS options, and report a failure before anything ran.
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>

#include "rover/common/exit_code.hpp"
#include "rover/dds/cli_options.hpp"
#include "rover/dds/participant.hpp"
#include "rover/record/recorder.hpp"

namespace rover::bridge_app {

/// `every_topic`: the participant of a recorder or live bridge, which subscribes to
/// whatever it discovers: created not yet enabled (record::CreateDisabledParticipant)
/// and, with discovery servers, a super client, which hears of every endpoint (a plain
/// client hears only of those its own endpoints match, and it has none yet).
inline Result<std::unique_ptr<dds::Participant>> MakeParticipant(const dds::DdsCliOptions& options,
                                                                 const std::string& name,
                                                                 bool every_topic = false) {
  dds::ParticipantOptions participant = dds::ToParticipantOptions(options, name);
  if (!every_topic) return dds::Participant::Create(participant);
  participant.discovery_role = dds::DiscoveryRole::kSuperClient;
  return record::CreateDisabledParticipant(participant);
}

/// The topics the enclave's grant allows (everything when unsecured); the enclave was
/// checked when the participant was made, so a failure here is a usage error too.
inline Result<dds::TopicAccess> GrantedTopics(const dds::DdsCliOptions& options) {
  return dds::ReadTopicAccess(options.security, static_cast<int64_t>(std::time(nullptr)));
}

/// The process's exit code once its credentials ran out while it ran
/// (dds::CredentialsWatch): a runtime failure, whatever the run returned.
inline int ExitAfterRun(const dds::CredentialsWatch& credentials, int code) {
  return credentials.expired() ? cli::kExitRuntime : code;
}

/// A failure before anything runs: "<what>: <message>" on stderr, and the exit code of
/// its StatusCode.
inline int FailBeforeRun(const char* what, const Status& status) {
  std::fprintf(stderr, "%s: %s\n", what, status.message().c_str());
  return cli::ExitCodeFor(status);
}

}  // namespace rover::bridge_app

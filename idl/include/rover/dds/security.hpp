#pragma once
// DDS Security for every roverlink participant: which keystore and enclave to use
// (flags, else the ROS 2 environment variables), and the check that runs before a
// secured participant is created. Enforce only: when security is requested and any
// file is missing, unreadable, mis-signed or expired, the process refuses to start
// (exit 2) naming the file and the reason; it never falls back to an unsecured
// participant. docs/SECURITY.md.
#include <cstdint>
#include <functional>
#include <string>

#include "rover/common/status.hpp"

namespace rover::dds {

struct SecurityOptions {
  std::string keystore;  ///< keystore directory; empty = security off
  std::string enclave;   ///< enclave name inside it (e.g. "operator")
  [[nodiscard]] bool enabled() const { return !keystore.empty(); }
};

/// Looks an environment variable up; nullptr when unset (tests pass their own).
using EnvLookup = std::function<const char*(const char*)>;

/// Resolves the security options from the flags and, where a flag is empty, the
/// ROS 2 variables: ROS_SECURITY_ENABLE=true with ROS_SECURITY_KEYSTORE, and
/// ROS_SECURITY_ENCLAVE_OVERRIDE for the enclave. ROS_SECURITY_STRATEGY must be
/// unset or Enforce. A kInvalidArgument Status on a contradiction (e.g. security
/// enabled but no keystore, or no enclave).
[[nodiscard]] Status ResolveSecurityOptions(const std::string& keystore_flag, const std::string& enclave_flag,
                                            const EnvLookup& env, SecurityOptions* out);

/// What to warn about when security stays off although ROS 2's security variables are
/// set (ROS_SECURITY_KEYSTORE or ROS_SECURITY_ENCLAVE_OVERRIDE without
/// ROS_SECURITY_ENABLE=true): "" when nothing is set or security is on.
[[nodiscard]] std::string UnusedSecurityEnvironment(const SecurityOptions& resolved, const EnvLookup& env);

/// kInvalidArgument when a Fast DDS XML profile sets DDS Security's own properties
/// (dds.sec.*): they would replace the files the pre-check verified (Fast DDS takes the
/// profile's first). `xml` is the profile's text, `path` names it in the message.
[[nodiscard]] Status CheckProfileHasNoSecurity(const std::string& xml, const std::string& path);

/// Checks every file the enclave needs at `now_unix_s` (rover::security::VerifyEnclave);
/// a kPermissionDenied Status with one "file: reason" line per problem.
[[nodiscard]] Status CheckEnclave(const SecurityOptions& options, int64_t now_unix_s);

}  // namespace rover::dds

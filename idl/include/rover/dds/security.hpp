#pragma once
// DDS Security for every roverlink participant: which keystore and enclave to use
// (flags, else the ROS 2 environment variables), and the check that runs before a
// secured participant is created. Enforce only: when security is requested and any
// file is missing, unreadable, mis-signed or expired, the process refuses to start
// (exit 2) naming the file and the reason; it never falls back to an unsecured
// participant. docs/SECURITY.md.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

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

/// When a secured participant's credentials stop being valid: the first end of its
/// certificate's, its grant's and the two CAs' validity (rover::security::
/// DescribeEnclave). Peers check a certificate only when they meet it, so a process
/// must watch its own.
struct CredentialsLifetime {
  std::string enclave;
  int64_t expires_unix_s = 0;  ///< 0 = unsecured: never
  std::string what;            ///< "certificate", "grant", "identity CA", "permissions CA"
};

/// The lifetime of the enclave's credentials; kInvalidArgument naming the file when
/// they cannot be read (CheckEnclave reports why).
[[nodiscard]] Result<CredentialsLifetime> ReadCredentialsLifetime(const SecurityOptions& options,
                                                                  int64_t now_unix_s);

/// Which topics a participant's grant lets it publish and subscribe (DDS names), for
/// processes that take whatever they find (recorder, live server, player) and must
/// not ask for a reader or writer access control refuses. Both empty when unsecured.
struct TopicAccess {
  std::function<bool(const std::string&)> may_publish;
  std::function<bool(const std::string&)> may_subscribe;
};
[[nodiscard]] Result<TopicAccess> ReadTopicAccess(const SecurityOptions& options, int64_t now_unix_s);

/// Acts on a process's own credentials running out: a warning once fewer than
/// security::kExpiryWarningDays (7) are left (at once, or when that time comes), and at expiry an
/// error and `on_expiry`, by default raise(SIGTERM), so the process runs its own
/// orderly stop (the vehicle commands zero wheels first). One sleeping thread; none
/// when unsecured.
class CredentialsWatch {
 public:
  explicit CredentialsWatch(CredentialsLifetime lifetime, std::function<void()> on_expiry = {});
  ~CredentialsWatch();
  CredentialsWatch(const CredentialsWatch&) = delete;
  CredentialsWatch& operator=(const CredentialsWatch&) = delete;
  /// Whether the credentials expired while the process ran (its exit code says so).
  [[nodiscard]] bool expired() const;

 private:
  void Run();

  CredentialsLifetime lifetime_;
  std::function<void()> on_expiry_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  bool expired_ = false;
  std::thread thread_;
};

}  // namespace rover::dds

#pragma once
// A DDS Security keystore for roverlink, laid out like an SROS2 keystore so ROS 2
// users recognise it (docs/SECURITY.md):
//
//   <keystore>/public/{identity_ca,permissions_ca}.cert.pem
//   <keystore>/private/{identity_ca,permissions_ca}.key.pem        (0600, dir 0700)
//   <keystore>/enclaves/governance.{xml,p7s}
//   <keystore>/public/crl.pem                                      (identity CA's CRL)
//   <keystore>/enclaves/<name>/{cert.pem,key.pem,identity_ca.cert.pem,
//                               permissions_ca.cert.pem,governance.p7s,
//                               permissions.xml,permissions.p7s,crl.pem}
//
// Creation and verification on OpenSSL's libcrypto: the same code that writes a
// keystore checks it before a participant uses it (the executables' Enforce mode).
// Files only, no DDS; the time is always passed in.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "rover/common/status.hpp"

namespace rover::security {

/// The seven files one participant (an enclave) needs, as paths.
struct EnclaveFiles {
  std::string dir;
  std::string identity_ca;     ///< identity_ca.cert.pem
  std::string cert;            ///< cert.pem (signed by the identity CA)
  std::string key;             ///< key.pem (the participant's private key)
  std::string permissions_ca;  ///< permissions_ca.cert.pem
  std::string governance;      ///< governance.p7s (signed by the permissions CA)
  std::string permissions;     ///< permissions.p7s (signed by the permissions CA)
  std::string crl;             ///< crl.pem: the identity CA's revocations (optional)
};

/// The enclave directory of `name` in `keystore` ("/rover/operator" and
/// "rover/operator" are the same enclave).
[[nodiscard]] EnclaveFiles EnclavePaths(const std::string& keystore, const std::string& name);

/// One reason a file is unusable: the file and why.
struct Problem {
  std::string file;
  std::string reason;
};

/// Everything a participant would trip over, checked before it is created: every
/// file present and readable, the key matches the certificate, the certificate
/// chains to the identity CA, is valid at `now_unix_s` and not revoked by the
/// enclave's CRL (itself signed by the identity CA and current), governance and
/// permissions are S/MIME documents signed by the permissions CA, and the
/// permissions hold a grant for this certificate's subject valid at `now_unix_s`.
/// Empty when the enclave is usable.
[[nodiscard]] std::vector<Problem> VerifyEnclave(const EnclaveFiles& files, int64_t now_unix_s);

/// Validity window [s since the Unix epoch, UTC].
struct Validity {
  int64_t not_before_unix_s = 0;
  int64_t not_after_unix_s = 0;
};

/// What a participant may publish and subscribe (DDS topic names, wildcards * ?).
struct Rules {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

/// The topics that move the rover or feed its estimate (commands, e-stop, wheel
/// commands, sensors). Every grant denies publishing each of them that its publish
/// list does not name exactly, ahead of its allow rule: a wildcard never grants one.
[[nodiscard]] std::vector<std::string> GuardedTopics();

/// One rule of a grant; Fast DDS evaluates a grant's rules in order and the first one
/// whose publish (subscribe) list matches a topic decides.
struct GrantRule {
  bool allow = true;
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

/// What a permissions document grants one subject.
struct Grant {
  std::string subject;
  Validity validity;
  std::vector<GrantRule> rules;
  bool default_allow = false;
  /// Whether the rules let the holder publish / subscribe `topic` (DDS name).
  [[nodiscard]] bool MayPublish(const std::string& topic) const;
  [[nodiscard]] bool MaySubscribe(const std::string& topic) const;
};

/// The grant of the enclave's own certificate subject, from the signed permissions
/// (verified against the permissions CA at `now_unix_s`); kPermissionDenied naming
/// the file when the document or the grant cannot be read.
[[nodiscard]] Result<Grant> ReadGrant(const EnclaveFiles& files, int64_t now_unix_s);

/// One certificate the identity CA revoked.
struct Revocation {
  std::string serial_hex;  ///< the certificate's serial, upper-case hex
  int64_t revoked_unix_s = 0;
};

/// What `rover-keystore status` shows of an enclave and what a running participant
/// watches: its certificate, its grant, and when the first of them (or of the CAs
/// behind them) stops being valid.
/// Days before its credentials expire from which a process warns and `status` says
/// "expires soon".
inline constexpr int kExpiryWarningDays = 7;

struct EnclaveStatus {
  std::string serial_hex;
  Validity certificate;
  Grant grant;
  bool revoked = false;
  int64_t expires_unix_s = 0;     ///< the earliest end of the four validity windows
  std::string expires_what;       ///< which one: "certificate", "grant", "identity CA", ...
  std::vector<Problem> problems;  ///< VerifyEnclave's, now: empty when it is usable
};
[[nodiscard]] Result<EnclaveStatus> DescribeEnclave(const EnclaveFiles& files, int64_t now_unix_s);

/// The default rules of a known role (operator, vehicle, plant, sim, recorder, live,
/// player, monitor); kInvalidArgument naming the known roles for any other.
[[nodiscard]] Result<Rules> RoleRules(const std::string& role);
/// The known role names, for help texts.
[[nodiscard]] std::vector<std::string> RoleNames();

struct InitOptions {
  Validity ca_validity;  ///< of both CAs
  int domain_min = 0;    ///< governance applies to domains [min, max]
  int domain_max = 232;
  std::string organization = "roverlink";
};

struct EnclaveOptions {
  Rules rules;
  Validity validity;       ///< of the certificate and of the permissions grant
  int64_t now_unix_s = 0;  ///< when a rotation revokes the old certificate
  int domain_min = 0;
  int domain_max = 232;
};

/// Result of a keystore operation: the project's Status (docs/ERRORS.md), whose
/// message names the file.
using ::rover::Status;
using ::rover::StatusCode;

/// Creates the keystore: both CAs (EC prime256v1, self-signed), the default
/// governance, signed. Refuses to overwrite an existing CA.
Status InitKeystore(const std::string& keystore, const InitOptions& options);

/// Creates (or re-creates, which rotates the key) enclave `name`: a fresh key pair,
/// a certificate for subject CN=<name>,OU=<serial>,O=<org> with a new random serial
/// (in its subject too, so an older grant names no later certificate) signed by the
/// identity CA, permissions with `options.rules` signed by the permissions CA, and
/// copies of the CA certificates, the governance and the CRL. Rotation revokes the
/// certificate it replaces (RevokeEnclave), so the old key and its older, perhaps
/// wider, grant stop working with the new one's start.
Status CreateEnclave(const std::string& keystore, const std::string& name, const EnclaveOptions& options);

/// Revokes enclave `name`'s current certificate: adds its serial to the identity CA's
/// CRL (public/crl.pem, re-signed, valid as long as the CA) and copies the CRL into
/// every enclave, where each participant hands it to Fast DDS and checks its own
/// certificate against it. `revoked` (optional) receives the entry.
Status RevokeEnclave(const std::string& keystore, const std::string& name, int64_t now_unix_s,
                     Revocation* revoked = nullptr);

/// Signs the keystore's CRL again (issuing an empty one when it has none) and copies it
/// into every enclave: for a keystore from before CRLs, or an enclave that lost its copy.
Status RefreshCrl(const std::string& keystore);

/// The certificates the keystore's CRL revokes (empty when it has none).
[[nodiscard]] Result<std::vector<Revocation>> ListRevocations(const std::string& keystore);

/// Re-signs governance.xml (after an edit) and copies it into every enclave.
Status ResignGovernance(const std::string& keystore);

/// The enclave names in the keystore, sorted.
[[nodiscard]] std::vector<std::string> ListEnclaves(const std::string& keystore);

/// Governance XML: unauthenticated participants refused, join access control,
/// discovery and liveliness encrypted, RTPS messages signed, every rt/rover/*
/// and rt/cmd_vel topic (and any other) with encrypted data and metadata.
[[nodiscard]] std::string GovernanceXml(int domain_min, int domain_max);
/// Permissions XML for one subject (RFC 2253 text, as Fast DDS compares it).
[[nodiscard]] std::string PermissionsXml(const std::string& grant_name, const std::string& subject,
                                         const Rules& rules, const Validity& validity, int domain_min,
                                         int domain_max);

/// "2026-12-15T06:40:00" (UTC, a trailing Z allowed) <-> seconds since the epoch;
/// ParseUtc gives kParseError quoting the text when it does not parse.
[[nodiscard]] std::string FormatUtc(int64_t unix_s);
[[nodiscard]] Result<int64_t> ParseUtc(const std::string& text);

}  // namespace rover::security

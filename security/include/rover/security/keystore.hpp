#pragma once
// A DDS Security keystore for roverlink, laid out like an SROS2 keystore so ROS 2
// users recognise it (docs/SECURITY.md):
//
//   <keystore>/public/{identity_ca,permissions_ca}.cert.pem
//   <keystore>/private/{identity_ca,permissions_ca}.key.pem        (0600, dir 0700)
//   <keystore>/enclaves/governance.{xml,p7s}
//   <keystore>/enclaves/<name>/{cert.pem,key.pem,identity_ca.cert.pem,
//                               permissions_ca.cert.pem,governance.p7s,
//                               permissions.xml,permissions.p7s}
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
/// chains to the identity CA and is valid at `now_unix_s`, governance and
/// permissions are S/MIME documents signed by the permissions CA, and the
/// permissions hold a grant for this certificate's subject valid at `now_unix_s`.
/// Empty when the enclave is usable.
[[nodiscard]] std::vector<Problem> VerifyEnclave(const EnclaveFiles& files, int64_t now_unix_s);

/// What a participant may publish and subscribe (DDS topic names, wildcards * ?).
struct Rules {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

/// The default rules of a known role (operator, vehicle, plant, recorder, live,
/// player, monitor); kInvalidArgument naming the known roles for any other.
[[nodiscard]] Result<Rules> RoleRules(const std::string& role);
/// The known role names, for help texts.
[[nodiscard]] std::vector<std::string> RoleNames();

/// Validity window [s since the Unix epoch, UTC].
struct Validity {
  int64_t not_before_unix_s = 0;
  int64_t not_after_unix_s = 0;
};

struct InitOptions {
  Validity ca_validity;  ///< of both CAs
  int domain_min = 0;    ///< governance applies to domains [min, max]
  int domain_max = 232;
  std::string organization = "roverlink";
};

struct EnclaveOptions {
  Rules rules;
  Validity validity;  ///< of the certificate and of the permissions grant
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
/// a certificate for subject CN=<name> signed by the identity CA, permissions with
/// `options.rules` signed by the permissions CA, and copies of the CA
/// certificates and the governance.
Status CreateEnclave(const std::string& keystore, const std::string& name, const EnclaveOptions& options);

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

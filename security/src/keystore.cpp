// The keystore operations: create the CAs and enclaves, re-sign governance, list and
// verify enclaves. The OpenSSL pieces are keystore_openssl.cpp's, the documents'
// content keystore_xml.cpp's.
#include "rover/security/keystore.hpp"

#include <openssl/err.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "keystore_openssl.hpp"
#include "keystore_xml.hpp"
#include "rover/common/file.hpp"

namespace rover::security {
namespace fs = std::filesystem;

namespace {

std::string Normalize(const std::string& name) {
  std::string n = name;
  while (!n.empty() && n.front() == '/') n.erase(n.begin());
  while (!n.empty() && n.back() == '/') n.pop_back();
  return n;
}

bool ValidEnclaveName(const std::string& name) {
  if (name.empty()) return false;
  std::stringstream s(name);
  std::string part;
  while (std::getline(s, part, '/')) {
    if (part.empty() || part == "." || part == "..") return false;
    for (char c : part) {
      if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_' && c != '-' && c != '.') return false;
    }
  }
  return true;
}

struct Ca {
  CertPtr cert;
  KeyPtr key;
};

Status LoadCa(const std::string& keystore, const std::string& which, Ca* ca) {
  const std::string cert_path = keystore + "/public/" + which + ".cert.pem";
  const std::string key_path = keystore + "/private/" + which + ".key.pem";
  const auto cert_text = ReadFile(cert_path);
  if (!cert_text.ok()) {
    return Status(cert_text.status().code(), cert_text.status().message() + " (run rover-keystore init)");
  }
  ca->cert = ParseCert(*cert_text);
  if (!ca->cert) return Status(StatusCode::kParseError, cert_path + ": not a PEM certificate");
  ROVER_ASSIGN_OR_RETURN(const std::string key_text, ReadFile(key_path));
  ca->key = ParseKey(key_text);
  if (!ca->key) return Status(StatusCode::kParseError, key_path + ": not a PEM private key");
  return Status::Ok();
}

// Every level it creates gets `mode` explicitly (not whatever the umask leaves: the
// keystore root and nested enclave folders would be group-writable under umask 002);
// the last level gets it even if it existed.
Status MakeDirs(const std::string& dir, mode_t mode) {
  fs::path level;
  for (const fs::path& part : fs::path(dir)) {
    level /= part;
    std::error_code ec;
    if (fs::exists(level, ec)) continue;
    if (::mkdir(level.c_str(), mode) != 0 && errno != EEXIST) {
      return Status(StatusCode::kIoError,
                    level.string() + ": cannot create directory (" + std::strerror(errno) + ")");
    }
    if (::chmod(level.c_str(), mode) != 0)
      return Status(StatusCode::kIoError, level.string() + ": cannot chmod");
  }
  if (::chmod(dir.c_str(), mode) != 0) return Status(StatusCode::kIoError, dir + ": cannot chmod");
  return Status::Ok();
}

// As ssh's StrictModes: a private key others can read is no longer private, and a
// directory others can write lets them replace the enclave's files.
void CheckModes(const EnclaveFiles& f, std::vector<Problem>* problems) {
  struct stat st {};
  if (::stat(f.key.c_str(), &st) == 0 && (st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof(mode), "%03o", static_cast<unsigned>(st.st_mode & 0777));
    problems->push_back(
        {f.key, std::string("readable by group or others (mode ") + mode + "): chmod 600 it"});
  }
  for (fs::path dir = f.dir; !dir.empty(); dir = dir.parent_path()) {
    if (::stat(dir.c_str(), &st) == 0 && (st.st_mode & 022) != 0 && (st.st_mode & S_ISVTX) == 0) {
      problems->push_back({dir.string(), "writable by group or others: chmod go-w it"});
      break;
    }
    if (dir == dir.parent_path()) break;
  }
}

Status CopyInto(const std::string& from, const std::string& to) {
  ROVER_ASSIGN_OR_RETURN(const std::string text, ReadFile(from));
  return WriteFileAtomically(to, text, 0644);
}

std::string CrlPath(const std::string& keystore) { return keystore + "/public/crl.pem"; }

// The enclave's CRL (when it has one) must come from its identity CA and be current:
// Fast DDS checks every certificate against it, so an expired CRL would refuse every
// peer. A certificate on it is refused here as Fast DDS's peers will refuse it.
void CheckRevocation(const EnclaveFiles& f, X509* identity_ca, X509* cert, int64_t now_unix_s,
                     std::vector<Problem>* problems) {
  // Required: without it Fast DDS would accept every revoked peer, without a word.
  if (!fs::exists(f.crl)) {
    problems->push_back({f.crl,
                         "missing: copy the keystore's public/crl.pem here (rover-keystore refresh-crl "
                         "issues one and copies it into every enclave)"});
    return;
  }
  const auto text = ReadFile(f.crl);
  if (!text.ok()) {
    problems->push_back({f.crl, Reason(text.status(), f.crl)});
    return;
  }
  CrlPtr crl = ParseCrl(*text);
  if (!crl) {
    problems->push_back({f.crl, "not a PEM certificate revocation list: " + OpenSslError()});
    return;
  }
  if (identity_ca != nullptr && X509_CRL_verify(crl.get(), X509_get0_pubkey(identity_ca)) != 1) {
    ERR_clear_error();
    problems->push_back({f.crl, "not signed by the identity CA in " + f.identity_ca});
    return;
  }
  if (const int64_t next = CrlNextUpdateUnix(crl.get()); next != 0 && now_unix_s > next) {
    problems->push_back({f.crl, "expired on " + FormatUtc(next) + " UTC (peers would refuse everyone)"});
  }
  if (const int64_t last = CrlLastUpdateUnix(crl.get()); now_unix_s < last) {
    problems->push_back(
        {f.crl, "not valid before " + FormatUtc(last) + " UTC: is this machine's clock behind?"});
  }
  if (cert == nullptr) return;
  X509_REVOKED* entry = nullptr;
  if (X509_CRL_get0_by_serial(crl.get(), &entry, X509_get0_serialNumber(cert)) == 1) {
    problems->push_back({f.cert, "certificate revoked (serial " + SerialHex(cert) +
                                     "): create a new one with rover-keystore create-enclave"});
  }
}

// Adds `serial_hex` to the keystore's CRL (created when missing), re-signs it, and
// copies it into every enclave.
Status AddRevocation(const std::string& keystore, const Revocation& revocation) {
  Ca ca;
  if (auto s = LoadCa(keystore, "identity_ca", &ca); !s.ok()) return s;
  std::vector<Revocation> revoked;
  uint64_t number = 0;
  if (fs::exists(CrlPath(keystore))) {
    ROVER_ASSIGN_OR_RETURN(const std::string text, ReadFile(CrlPath(keystore)));
    CrlPtr old = ParseCrl(text);
    if (!old) return Status(StatusCode::kParseError, CrlPath(keystore) + ": not a PEM CRL");
    // Its entries are signed again below: only ever those the CA itself signed.
    if (X509_CRL_verify(old.get(), X509_get0_pubkey(ca.cert.get())) != 1) {
      ERR_clear_error();
      return Status(
          StatusCode::kPermissionDenied,
          CrlPath(keystore) + ": not signed by this keystore's identity CA; refusing to re-sign it");
    }
    revoked = CrlEntries(old.get());
    number = CrlNumber(old.get());
  }
  const bool known = std::any_of(revoked.begin(), revoked.end(),
                                 [&](const Revocation& r) { return r.serial_hex == revocation.serial_hex; });
  if (!known && !revocation.serial_hex.empty()) revoked.push_back(revocation);
  // Revocations only ever add to it. Dated from the CA's own start, valid as long as the CA: a CRL that is
  // not yet valid on a machine whose clock lags (a rover without a real-time clock) would fail every
  // certificate check there, its own included.
  CrlPtr crl = MakeCrl(ca.cert.get(), ca.key.get(), revoked, NotBeforeUnix(ca.cert.get()),
                       NotAfterUnix(ca.cert.get()), number + 1);
  const std::string pem = crl ? CrlPem(crl.get()) : "";
  if (pem.empty()) return Status(StatusCode::kInternal, "cannot sign the CRL: " + OpenSslError());
  if (auto s = WriteFileAtomically(CrlPath(keystore), pem, 0644); !s.ok()) return s;
  for (const auto& name : ListEnclaves(keystore)) {
    if (auto s = CopyInto(CrlPath(keystore), EnclavePaths(keystore, name).crl); !s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace

EnclaveFiles EnclavePaths(const std::string& keystore, const std::string& name) {
  EnclaveFiles f;
  f.dir = keystore + "/enclaves/" + Normalize(name);
  f.identity_ca = f.dir + "/identity_ca.cert.pem";
  f.cert = f.dir + "/cert.pem";
  f.key = f.dir + "/key.pem";
  f.permissions_ca = f.dir + "/permissions_ca.cert.pem";
  f.governance = f.dir + "/governance.p7s";
  f.permissions = f.dir + "/permissions.p7s";
  f.crl = f.dir + "/crl.pem";
  return f;
}

std::vector<Problem> VerifyEnclave(const EnclaveFiles& f, int64_t now_unix_s) {
  std::vector<Problem> problems;
  ERR_clear_error();
  if (!fs::is_directory(f.dir)) {
    problems.push_back({f.dir, "missing enclave directory (create it with rover-keystore create-enclave)"});
    return problems;
  }
  CheckModes(f, &problems);
  auto identity_ca = LoadCert(f.identity_ca, &problems);
  auto cert = LoadCert(f.cert, &problems);
  auto permissions_ca = LoadCert(f.permissions_ca, &problems);
  KeyPtr key;
  if (const auto key_text = ReadFile(f.key); !key_text.ok()) {
    problems.push_back({f.key, Reason(key_text.status(), f.key)});
  } else {
    key = ParseKey(*key_text);
    // Never echo the key's content, only that it did not parse.
    if (!key) problems.push_back({f.key, "not a PEM private key (or encrypted)"});
  }
  if (identity_ca) {
    if (auto p = DateProblem(identity_ca.get(), now_unix_s); !p.empty())
      problems.push_back({f.identity_ca, p});
  }
  if (permissions_ca) {
    if (auto p = DateProblem(permissions_ca.get(), now_unix_s); !p.empty())
      problems.push_back({f.permissions_ca, p});
  }
  std::string subject;
  if (cert) {
    subject = NameRfc2253(X509_get_subject_name(cert.get()));
    if (auto p = DateProblem(cert.get(), now_unix_s); !p.empty()) problems.push_back({f.cert, p});
    if (key && X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      problems.push_back({f.key, "does not belong to the certificate " + f.cert});
    }
    CheckRevocation(f, identity_ca.get(), cert.get(), now_unix_s, &problems);
    if (identity_ca) {
      auto store = StoreWith(identity_ca.get(), now_unix_s);
      StoreCtxPtr ctx(X509_STORE_CTX_new());
      X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
      if (X509_verify_cert(ctx.get()) != 1) {
        const int err = X509_STORE_CTX_get_error(ctx.get());
        // Date problems are reported above with the dates; name the others.
        if (err != X509_V_ERR_CERT_HAS_EXPIRED && err != X509_V_ERR_CERT_NOT_YET_VALID) {
          problems.push_back({f.cert, std::string("not issued by the identity CA in ") + f.identity_ca +
                                          ": " + X509_verify_cert_error_string(err)});
        }
      }
      ERR_clear_error();
    }
  }
  if (permissions_ca) {
    std::string governance;
    if (VerifySmime(f.governance, permissions_ca.get(), now_unix_s, &governance, &problems) &&
        governance.find("<domain_access_rules>") == std::string::npos) {
      problems.push_back({f.governance, "signed, but holds no <domain_access_rules>"});
    }
    std::string permissions;
    if (VerifySmime(f.permissions, permissions_ca.get(), now_unix_s, &permissions, &problems) && cert) {
      // This certificate's grant must be valid now: Fast DDS ignores grants outside
      // their window and then refuses the participant.
      if (auto p = GrantProblem(permissions, subject, now_unix_s); !p.empty()) {
        problems.push_back({f.permissions, p});
      }
    }
  }
  return problems;
}

Status InitKeystore(const std::string& keystore, const InitOptions& options) {
  for (const char* which : {"identity_ca", "permissions_ca"}) {
    const std::string key_path = keystore + "/private/" + which + ".key.pem";
    if (fs::exists(key_path)) {
      return Status(StatusCode::kInvalidArgument,
                    key_path + ": exists; refusing to replace a CA (every enclave would be invalidated)");
    }
  }
  if (auto s = MakeDirs(keystore + "/public", 0755); !s.ok()) return s;
  if (auto s = MakeDirs(keystore + "/private", 0700); !s.ok()) return s;
  if (auto s = MakeDirs(keystore + "/enclaves", 0755); !s.ok()) return s;
  for (const char* which : {"identity_ca", "permissions_ca"}) {
    auto key = NewKey();
    if (!key)
      return Status(StatusCode::kInternal,
                    std::string("cannot generate the ") + which + " key: " + OpenSslError());
    auto cert = MakeCert(std::string("roverlink ") + which, options.organization, key.get(), nullptr, nullptr,
                         options.ca_validity, true);
    if (!cert)
      return Status(StatusCode::kInternal,
                    std::string("cannot create the ") + which + " certificate: " + OpenSslError());
    if (auto s = WriteFileAtomically(keystore + "/private/" + which + ".key.pem", KeyPem(key.get()), 0600);
        !s.ok())
      return s;
    if (auto s = WriteFileAtomically(keystore + "/public/" + which + ".cert.pem", CertPem(cert.get()), 0644);
        !s.ok())
      return s;
  }
  if (auto s = WriteFileAtomically(keystore + "/enclaves/governance.xml",
                                   GovernanceXml(options.domain_min, options.domain_max), 0644);
      !s.ok()) {
    return s;
  }
  // An empty CRL from the start, so every enclave hands Fast DDS one.
  if (auto s = AddRevocation(keystore, {"", options.ca_validity.not_before_unix_s}); !s.ok()) return s;
  return ResignGovernance(keystore);
}

Status ResignGovernance(const std::string& keystore) {
  Ca ca;
  if (auto s = LoadCa(keystore, "permissions_ca", &ca); !s.ok()) return s;
  const std::string xml_path = keystore + "/enclaves/governance.xml";
  ROVER_ASSIGN_OR_RETURN(const std::string xml, ReadFile(xml_path));
  std::string signed_text;
  if (!SignSmime(xml, ca.cert.get(), ca.key.get(), &signed_text)) {
    return Status(StatusCode::kInternal, xml_path + ": cannot sign: " + OpenSslError());
  }
  const std::string p7s = keystore + "/enclaves/governance.p7s";
  if (auto s = WriteFileAtomically(p7s, signed_text, 0644); !s.ok()) return s;
  for (const auto& name : ListEnclaves(keystore)) {
    if (auto s = CopyInto(p7s, EnclavePaths(keystore, name).governance); !s.ok()) return s;
  }
  return Status::Ok();
}

Status CreateEnclave(const std::string& keystore, const std::string& raw_name,
                     const EnclaveOptions& options) {
  const std::string name = Normalize(raw_name);
  if (!ValidEnclaveName(name)) {
    return Status(StatusCode::kInvalidArgument,
                  "invalid enclave name '" + raw_name + "' (letters, digits, _ - . and / between parts)");
  }
  if (options.validity.not_after_unix_s <= options.validity.not_before_unix_s) {
    return Status(StatusCode::kInvalidArgument, "enclave '" + name + "': validity ends before it starts");
  }
  Ca identity, permissions;
  if (auto s = LoadCa(keystore, "identity_ca", &identity); !s.ok()) return s;
  if (auto s = LoadCa(keystore, "permissions_ca", &permissions); !s.ok()) return s;
  const EnclaveFiles f = EnclavePaths(keystore, name);
  if (auto s = MakeDirs(f.dir, 0755); !s.ok()) return s;
  // A rotation revokes the certificate it replaces before anything is written: a
  // failure later leaves the enclave unusable, never the old certificate valid.
  if (const auto old = ReadFile(f.cert); old.ok()) {
    if (CertPtr old_cert = ParseCert(*old)) {
      const int64_t now = options.now_unix_s != 0 ? options.now_unix_s : options.validity.not_before_unix_s;
      if (auto s = AddRevocation(keystore, {SerialHex(old_cert.get()), now}); !s.ok()) return s;
    }
  }

  auto key = NewKey();
  if (!key)
    return Status(StatusCode::kInternal, "cannot generate a key for '" + name + "': " + OpenSslError());
  // The organisation of the identity CA, so every subject reads CN=<enclave>,O=<org>.
  std::string organization = "roverlink";
  const X509_NAME* ca_name = X509_get_subject_name(identity.cert.get());
  char org[256] = {};
  if (X509_NAME_get_text_by_NID(const_cast<X509_NAME*>(ca_name), NID_organizationName, org, sizeof org) > 0) {
    organization = org;
  }
  auto cert = MakeCert(name, organization, key.get(), identity.cert.get(), identity.key.get(),
                       options.validity, false);
  if (!cert)
    return Status(StatusCode::kInternal,
                  "cannot create the certificate of '" + name + "': " + OpenSslError());
  const std::string subject = NameRfc2253(X509_get_subject_name(cert.get()));
  const std::string xml =
      PermissionsXml(name, subject, options.rules, options.validity, options.domain_min, options.domain_max);
  std::string signed_permissions;
  if (!SignSmime(xml, permissions.cert.get(), permissions.key.get(), &signed_permissions)) {
    return Status(StatusCode::kInternal, "cannot sign the permissions of '" + name + "': " + OpenSslError());
  }
  if (auto s = WriteFileAtomically(f.key, KeyPem(key.get()), 0600); !s.ok()) return s;
  if (auto s = WriteFileAtomically(f.cert, CertPem(cert.get()), 0644); !s.ok()) return s;
  if (auto s = WriteFileAtomically(f.dir + "/permissions.xml", xml, 0644); !s.ok()) return s;
  if (auto s = WriteFileAtomically(f.permissions, signed_permissions, 0644); !s.ok()) return s;
  if (auto s = CopyInto(keystore + "/public/identity_ca.cert.pem", f.identity_ca); !s.ok()) return s;
  if (auto s = CopyInto(keystore + "/public/permissions_ca.cert.pem", f.permissions_ca); !s.ok()) return s;
  if (auto s = CopyInto(keystore + "/enclaves/governance.p7s", f.governance); !s.ok()) return s;
  // A keystore from before CRLs gets its first one here.
  if (!fs::exists(CrlPath(keystore))) return AddRevocation(keystore, {"", options.now_unix_s});
  return CopyInto(CrlPath(keystore), f.crl);
}

Status RefreshCrl(const std::string& keystore) { return AddRevocation(keystore, {"", 0}); }

Status RevokeEnclave(const std::string& keystore, const std::string& name, int64_t now_unix_s,
                     Revocation* revoked) {
  const EnclaveFiles f = EnclavePaths(keystore, name);
  ROVER_ASSIGN_OR_RETURN(const std::string text, ReadFile(f.cert));
  CertPtr cert = ParseCert(text);
  if (!cert) return Status(StatusCode::kParseError, f.cert + ": not a PEM certificate");
  const Revocation entry{SerialHex(cert.get()), now_unix_s};
  if (revoked != nullptr) *revoked = entry;
  return AddRevocation(keystore, entry);
}

Result<std::vector<Revocation>> ListRevocations(const std::string& keystore) {
  if (!fs::exists(CrlPath(keystore))) return std::vector<Revocation>{};
  ROVER_ASSIGN_OR_RETURN(const std::string text, ReadFile(CrlPath(keystore)));
  CrlPtr crl = ParseCrl(text);
  if (!crl) return Status(StatusCode::kParseError, CrlPath(keystore) + ": not a PEM CRL");
  return CrlEntries(crl.get());
}

Result<Grant> ReadGrant(const EnclaveFiles& f, int64_t now_unix_s) {
  std::vector<Problem> problems;
  CertPtr cert = LoadCert(f.cert, &problems);
  CertPtr permissions_ca = LoadCert(f.permissions_ca, &problems);
  std::string xml;
  const bool verified =
      cert && permissions_ca && VerifySmime(f.permissions, permissions_ca.get(), now_unix_s, &xml, &problems);
  if (!verified || !problems.empty()) {
    return Status(StatusCode::kPermissionDenied, problems.front().file + ": " + problems.front().reason);
  }
  const std::string subject = NameRfc2253(X509_get_subject_name(cert.get()));
  auto grant = FindGrant(xml, subject);
  if (!grant) return Status(StatusCode::kPermissionDenied, f.permissions + ": no grant for " + subject);
  return *grant;
}

Result<EnclaveStatus> DescribeEnclave(const EnclaveFiles& f, int64_t now_unix_s) {
  std::vector<Problem> problems;
  CertPtr cert = LoadCert(f.cert, &problems);
  CertPtr identity_ca = LoadCert(f.identity_ca, &problems);
  CertPtr permissions_ca = LoadCert(f.permissions_ca, &problems);
  if (!problems.empty()) {
    return Status(StatusCode::kPermissionDenied, problems.front().file + ": " + problems.front().reason);
  }
  EnclaveStatus out;
  out.serial_hex = SerialHex(cert.get());
  out.certificate = {NotBeforeUnix(cert.get()), NotAfterUnix(cert.get())};
  ROVER_ASSIGN_OR_RETURN(out.grant, ReadGrant(f, now_unix_s));
  out.problems = VerifyEnclave(f, now_unix_s);
  out.revoked = std::any_of(out.problems.begin(), out.problems.end(), [&](const Problem& p) {
    return p.file == f.cert && p.reason.rfind("certificate revoked", 0) == 0;
  });
  const std::pair<int64_t, const char*> ends[] = {{out.certificate.not_after_unix_s, "certificate"},
                                                  {out.grant.validity.not_after_unix_s, "grant"},
                                                  {NotAfterUnix(identity_ca.get()), "identity CA"},
                                                  {NotAfterUnix(permissions_ca.get()), "permissions CA"}};
  out.expires_unix_s = ends[0].first;
  out.expires_what = ends[0].second;
  for (const auto& [when, what] : ends) {
    if (when < out.expires_unix_s) {
      out.expires_unix_s = when;
      out.expires_what = what;
    }
  }
  return out;
}

std::vector<std::string> ListEnclaves(const std::string& keystore) {
  std::vector<std::string> names;
  const fs::path root = fs::path(keystore) / "enclaves";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) return names;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (it->is_directory() && fs::exists(it->path() / "cert.pem")) {
      names.push_back(fs::relative(it->path(), root).generic_string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace rover::security

#include "rover/security/keystore.hpp"

#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "rover/common/file.hpp"

namespace rover::security {
namespace fs = std::filesystem;

namespace {

// An OpenSSL object owned by a unique_ptr that frees it with its own free function.
template <auto kFree>
struct FreeWith {
  template <typename T>
  void operator()(T* p) const {
    kFree(p);
  }
};
using BioPtr = std::unique_ptr<BIO, FreeWith<BIO_free_all>>;
using CertPtr = std::unique_ptr<X509, FreeWith<X509_free>>;
using KeyPtr = std::unique_ptr<EVP_PKEY, FreeWith<EVP_PKEY_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, FreeWith<PKCS7_free>>;
using StorePtr = std::unique_ptr<X509_STORE, FreeWith<X509_STORE_free>>;
using StoreCtxPtr = std::unique_ptr<X509_STORE_CTX, FreeWith<X509_STORE_CTX_free>>;

/// The oldest OpenSSL error on this thread's queue (and clears the queue), for messages.
std::string OpenSslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "unknown OpenSSL error";
  char buffer[256];
  ERR_error_string_n(code, buffer, sizeof buffer);
  return buffer;
}

/// A file problem's reason without the path ReadFile puts before it (a Problem
/// carries the path beside its reason).
std::string Reason(const Status& status, const std::string& path) {
  const std::string& m = status.message();
  return m.rfind(path + ": ", 0) == 0 ? m.substr(path.size() + 2) : m;
}

std::string BioText(BIO* bio) {
  BUF_MEM* mem = nullptr;
  BIO_get_mem_ptr(bio, &mem);
  return mem == nullptr ? std::string() : std::string(mem->data, mem->length);
}

BioPtr MemBio(const std::string& text) {
  return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

CertPtr ParseCert(const std::string& pem) {
  auto bio = MemBio(pem);
  return CertPtr(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
}

KeyPtr ParseKey(const std::string& pem) {
  auto bio = MemBio(pem);
  return KeyPtr(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
}

/// Loads a certificate; nullptr with a Problem for `path` appended.
CertPtr LoadCert(const std::string& path, std::vector<Problem>* problems) {
  const auto text = ReadFile(path);
  if (!text.ok()) {
    problems->push_back({path, Reason(text.status(), path)});
    return nullptr;
  }
  auto cert = ParseCert(*text);
  if (!cert) problems->push_back({path, "not a PEM certificate: " + OpenSslError()});
  return cert;
}

std::string CertPem(X509* cert) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_X509(bio.get(), cert);
  return BioText(bio.get());
}

std::string KeyPem(EVP_PKEY* key) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr);
  return BioText(bio.get());
}

std::string NameRfc2253(const X509_NAME* name) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253);
  return BioText(bio.get());
}

/// Seconds since the epoch of an ASN1_TIME.
int64_t AsnTimeUnix(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return 0;
  return static_cast<int64_t>(timegm(&tm));
}

/// "not valid before/after ..." when `now_unix_s` is outside the certificate's window.
std::string DateProblem(X509* cert, int64_t now_unix_s) {
  const int64_t not_before = AsnTimeUnix(X509_get0_notBefore(cert));
  const int64_t not_after = AsnTimeUnix(X509_get0_notAfter(cert));
  if (now_unix_s < not_before) return "certificate not valid before " + FormatUtc(not_before) + " UTC";
  if (now_unix_s > not_after) return "certificate expired on " + FormatUtc(not_after) + " UTC";
  return "";
}

KeyPtr NewKey() {
  // EC P-256: key generation and signing are cheap (RSA key generation is far
  // slower), and Fast DDS's PKI-DH accepts ECDSA-SHA256 identities.
  return KeyPtr(EVP_PKEY_Q_keygen(nullptr, nullptr, "EC", "P-256"));
}

bool AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr) return false;
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  return ok == 1;
}

/// A certificate for `key` named CN=<common_name>, O=<organization>; self-signed
/// when `issuer` is null (a CA), else signed by `issuer`/`issuer_key`.
CertPtr MakeCert(const std::string& common_name, const std::string& organization, EVP_PKEY* key, X509* issuer,
                 EVP_PKEY* issuer_key, const Validity& validity, bool is_ca) {
  CertPtr cert(X509_new());
  if (!cert) return nullptr;
  X509_set_version(cert.get(), 2);
  uint64_t serial = 0;
  if (RAND_bytes(reinterpret_cast<unsigned char*>(&serial), sizeof serial) != 1) return nullptr;
  serial >>= 1;  // positive
  ASN1_INTEGER_set_uint64(X509_get_serialNumber(cert.get()), serial);
  ASN1_TIME_set(X509_getm_notBefore(cert.get()), static_cast<time_t>(validity.not_before_unix_s));
  ASN1_TIME_set(X509_getm_notAfter(cert.get()), static_cast<time_t>(validity.not_after_unix_s));
  X509_set_pubkey(cert.get(), key);
  X509_NAME* name = X509_get_subject_name(cert.get());
  X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(organization.c_str()), -1, -1, 0);
  X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8,
                             reinterpret_cast<const unsigned char*>(common_name.c_str()), -1, -1, 0);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  X509_set_issuer_name(cert.get(), X509_get_subject_name(signer));
  const bool ok = AddExtension(cert.get(), signer, NID_basic_constraints,
                               is_ca ? "critical,CA:TRUE" : "critical,CA:FALSE") &&
                  // A CA signs certificates and, here, the governance and permissions documents
                  // itself (S/MIME), hence digitalSignature.
                  AddExtension(cert.get(), signer, NID_key_usage,
                               is_ca ? "critical,digitalSignature,keyCertSign,cRLSign"
                                     : "critical,digitalSignature,keyAgreement") &&
                  AddExtension(cert.get(), signer, NID_subject_key_identifier, "hash") &&
                  (is_ca || AddExtension(cert.get(), signer, NID_authority_key_identifier, "keyid:always"));
  if (!ok) return nullptr;
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) == 0) return nullptr;
  return cert;
}

/// Signs `text` as a detached S/MIME text document (what `openssl smime -sign -text`
/// writes and what DDS Security's builtin access control reads).
bool SignSmime(const std::string& text, X509* cert, EVP_PKEY* key, std::string* out) {
  const int flags = PKCS7_DETACHED | PKCS7_TEXT;
  auto data = MemBio(text);
  Pkcs7Ptr p7(PKCS7_sign(cert, key, nullptr, data.get(), flags));
  if (!p7) return false;
  auto again = MemBio(text);
  BioPtr sink(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(sink.get(), p7.get(), again.get(), flags) != 1) return false;
  *out = BioText(sink.get());
  return true;
}

StorePtr StoreWith(X509* ca, int64_t now_unix_s) {
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()), static_cast<time_t>(now_unix_s));
  return store;
}

/// Verifies an S/MIME document against the permissions CA; its content on success.
bool VerifySmime(const std::string& path, X509* ca, int64_t now_unix_s, std::string* content,
                 std::vector<Problem>* problems) {
  const auto text = ReadFile(path);
  if (!text.ok()) {
    problems->push_back({path, Reason(text.status(), path)});
    return false;
  }
  auto in = MemBio(*text);
  BIO* raw_data = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &raw_data));
  BioPtr data(raw_data);
  if (!p7) {
    problems->push_back({path, "not an S/MIME signed document: " + OpenSslError()});
    return false;
  }
  auto store = StoreWith(ca, now_unix_s);
  BioPtr out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), data.get(), out.get(), PKCS7_TEXT) != 1) {
    problems->push_back({path, "signature does not verify against the permissions CA: " + OpenSslError()});
    return false;
  }
  *content = BioText(out.get());
  return true;
}

/// The text between <tag> and </tag> from `from`; npos-safe.
std::string Element(const std::string& xml, const std::string& tag, std::size_t from = 0) {
  const std::string open = "<" + tag + ">";
  const auto a = xml.find(open, from);
  if (a == std::string::npos) return "";
  const auto b = xml.find("</" + tag + ">", a);
  if (b == std::string::npos) return "";
  return xml.substr(a + open.size(), b - a - open.size());
}

/// An RFC 2253 name without optional spaces, lower case: what "the same subject" means.
std::string CanonicalName(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (std::isspace(static_cast<unsigned char>(c)) != 0) continue;
    out.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  return out;
}

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out.push_back(c);
    }
  }
  return out;
}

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

Status MakeDirs(const std::string& dir, mode_t mode) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Status(StatusCode::kIoError, dir + ": cannot create directory (" + ec.message() + ")");
  if (::chmod(dir.c_str(), mode) != 0) return Status(StatusCode::kIoError, dir + ": cannot chmod");
  return Status::Ok();
}

Status CopyInto(const std::string& from, const std::string& to) {
  ROVER_ASSIGN_OR_RETURN(const std::string text, ReadFile(from));
  return WriteFileAtomically(to, text, 0644);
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
  return f;
}

std::vector<Problem> VerifyEnclave(const EnclaveFiles& f, int64_t now_unix_s) {
  std::vector<Problem> problems;
  ERR_clear_error();
  if (!fs::is_directory(f.dir)) {
    problems.push_back({f.dir, "missing enclave directory (create it with rover-keystore create-enclave)"});
    return problems;
  }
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
      // Find this certificate's grant and check its validity window (Fast DDS
      // ignores grants outside their window and then refuses the participant).
      bool found = false;
      std::size_t at = 0;
      while ((at = permissions.find("<grant", at)) != std::string::npos) {
        const auto end = permissions.find("</grant>", at);
        if (end == std::string::npos) break;
        const std::string grant = permissions.substr(at, end - at);
        at = end;
        if (CanonicalName(Element(grant, "subject_name")) != CanonicalName(subject)) continue;
        found = true;
        const auto parsed_before = ParseUtc(Element(grant, "not_before"));
        const auto parsed_after = ParseUtc(Element(grant, "not_after"));
        const int64_t not_before = parsed_before.ok() ? *parsed_before : 0;
        const int64_t not_after = parsed_after.ok() ? *parsed_after : 0;
        if (!parsed_before.ok() || !parsed_after.ok()) {
          problems.push_back({f.permissions, "grant for " + subject + " has no readable validity dates"});
        } else if (now_unix_s < not_before) {
          problems.push_back({f.permissions, "grant for " + subject + " not valid before " +
                                                 FormatUtc(not_before) + " UTC"});
        } else if (now_unix_s > not_after) {
          problems.push_back(
              {f.permissions, "grant for " + subject + " expired on " + FormatUtc(not_after) + " UTC"});
        }
        break;
      }
      if (!found) problems.push_back({f.permissions, "no grant for the certificate's subject " + subject});
    }
  }
  return problems;
}

Result<Rules> RoleRules(const std::string& role) {
  Rules out;
  Rules* const rules = &out;
  // Wire names (rt/...): DDS Security matches the DDS topic name, not the ROS name.
  // The vehicle's ROS 2 standard outputs (docs/ROS2.md) are views too.
  const std::vector<std::string> ros2_outputs = {"rt/odom",         "rt/tf",          "rt/tf_static",
                                                 "rt/joint_states", "rt/diagnostics", "rt/robot_description"};
  std::vector<std::string> views = {"rt/rover/state", "rt/rover/description", "rt/rover/diagnostics",
                                    "rt/rover/dashboard/*", "rt/rover/sim/truth"};
  views.insert(views.end(), ros2_outputs.begin(), ros2_outputs.end());
  if (role == "operator") {
    rules->publish = {"rt/rover/cmd", "rt/cmd_vel", "rt/rover/estop", "rt/rover/dashboard/*"};
    rules->subscribe = views;
  } else if (role == "vehicle") {
    rules->publish = {"rt/rover/state", "rt/rover/description", "rt/rover/diagnostics", "rt/rover/wheel_cmd",
                      "rt/rover/sim/truth"};
    rules->publish.insert(rules->publish.end(), ros2_outputs.begin(), ros2_outputs.end());
    rules->subscribe = {"rt/rover/cmd", "rt/cmd_vel", "rt/rover/estop", "rt/rover/sensors"};
  } else if (role == "plant") {
    // A real drive/sensor driver on the plant topics.
    rules->publish = {"rt/rover/sensors"};
    rules->subscribe = {"rt/rover/wheel_cmd"};
  } else if (role == "recorder") {
    rules->publish = {};
    rules->subscribe = {"*"};
  } else if (role == "live") {
    // rover-bridge live (Foxglove WebSocket server): reads everything, publishes its
    // 3D scene and its own health. Letting its WebSocket clients drive is a decision
    // to make explicitly (--publish rt/cmd_vel ...): it turns every client into an operator.
    rules->publish = {"rt/rover/scene/*", "rt/rover/bridge/*"};
    rules->subscribe = {"*"};
  } else if (role == "player") {
    rules->publish = {"*"};
    rules->subscribe = {};
  } else if (role == "monitor") {
    // Read-only: dashboards and tests that watch the vehicle.
    rules->publish = {};
    rules->subscribe = views;
  } else {
    std::string known;
    for (const auto& name : RoleNames()) {
      if (!known.empty()) known += ", ";
      known += name;
    }
    return Status(StatusCode::kInvalidArgument, "unknown role '" + role + "' (" + known + ")");
  }
  return out;
}

std::vector<std::string> RoleNames() {
  return {"operator", "vehicle", "plant", "recorder", "live", "player", "monitor"};
}

std::string GovernanceXml(int domain_min, int domain_max) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n"
       "      <domains><id_range><min>"
    << domain_min << "</min><max>" << domain_max
    << "</max></id_range></domains>\n"
       "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>SIGN</rtps_protection_kind>\n"
       "      <topic_access_rules>\n";
  // rt/rover/* and rt/cmd_vel by name (the commands and the state), then every
  // other topic alike: a topic that matches no rule could not be created at all.
  for (const char* expression : {"rt/rover/*", "rt/cmd_vel", "*"}) {
    x << "        <topic_rule>\n"
         "          <topic_expression>"
      << expression
      << "</topic_expression>\n"
         "          <enable_discovery_protection>true</enable_discovery_protection>\n"
         "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
         "          <enable_read_access_control>true</enable_read_access_control>\n"
         "          <enable_write_access_control>true</enable_write_access_control>\n"
         "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
         "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
         "        </topic_rule>\n";
  }
  x << "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x.str();
}

std::string PermissionsXml(const std::string& grant_name, const std::string& subject, const Rules& rules,
                           const Validity& validity, int domain_min, int domain_max) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     "
       "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n"
       "    <grant name=\""
    << XmlEscape(grant_name)
    << "\">\n"
       "      <subject_name>"
    << XmlEscape(subject)
    << "</subject_name>\n"
       "      <validity>\n"
       "        <not_before>"
    << FormatUtc(validity.not_before_unix_s)
    << "</not_before>\n"
       "        <not_after>"
    << FormatUtc(validity.not_after_unix_s)
    << "</not_after>\n"
       "      </validity>\n";
  if (!rules.publish.empty() || !rules.subscribe.empty()) {
    x << "      <allow_rule>\n"
         "        <domains><id_range><min>"
      << domain_min << "</min><max>" << domain_max << "</max></id_range></domains>\n";
    if (!rules.publish.empty()) {
      x << "        <publish>\n          <topics>\n";
      for (const auto& t : rules.publish) x << "            <topic>" << XmlEscape(t) << "</topic>\n";
      x << "          </topics>\n        </publish>\n";
    }
    if (!rules.subscribe.empty()) {
      x << "        <subscribe>\n          <topics>\n";
      for (const auto& t : rules.subscribe) x << "            <topic>" << XmlEscape(t) << "</topic>\n";
      x << "          </topics>\n        </subscribe>\n";
    }
    x << "      </allow_rule>\n";
  }
  x << "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x.str();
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
  return CopyInto(keystore + "/enclaves/governance.p7s", f.governance);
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

std::string FormatUtc(int64_t unix_s) {
  const auto t = static_cast<time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm);
  return buffer;
}

Result<int64_t> ParseUtc(const std::string& raw) {
  std::string text = raw;
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())) != 0) text.pop_back();
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())) != 0)
    text.erase(text.begin());
  if (!text.empty() && text.back() == 'Z') text.pop_back();
  std::tm tm{};
  const char* end = strptime(text.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  if (end == nullptr || *end != '\0') {
    return Status(StatusCode::kParseError, "'" + raw + "' is not YYYY-MM-DDTHH:MM:SS (UTC)");
  }
  return static_cast<int64_t>(timegm(&tm));
}

}  // namespace rover::security

// The keystore's OpenSSL side: PEM in and out, certificates made and checked, S/MIME
// documents signed and verified.
#include "keystore_openssl.hpp"

#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509v3.h>

#include <ctime>

#include "rover/common/file.hpp"

namespace rover::security {

namespace {

std::string BioText(BIO* bio) {
  BUF_MEM* mem = nullptr;
  BIO_get_mem_ptr(bio, &mem);
  return mem == nullptr ? std::string() : std::string(mem->data, mem->length);
}

BioPtr MemBio(const std::string& text) {
  return BioPtr(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

/// Seconds since the epoch of an ASN1_TIME.
int64_t AsnTimeUnix(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return 0;
  return static_cast<int64_t>(timegm(&tm));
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

}  // namespace

std::string OpenSslError() {
  const unsigned long code = ERR_get_error();
  ERR_clear_error();
  if (code == 0) return "unknown OpenSSL error";
  char buffer[256];
  ERR_error_string_n(code, buffer, sizeof buffer);
  return buffer;
}

std::string Reason(const Status& status, const std::string& path) {
  const std::string& m = status.message();
  return m.rfind(path + ": ", 0) == 0 ? m.substr(path.size() + 2) : m;
}

CertPtr ParseCert(const std::string& pem) {
  auto bio = MemBio(pem);
  return CertPtr(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
}

KeyPtr ParseKey(const std::string& pem) {
  auto bio = MemBio(pem);
  return KeyPtr(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr));
}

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
  if (!is_ca) {
    // The serial in the subject too: a grant names its certificate's subject, so the
    // grant of a rotated (replaced) certificate matches no later one.
    const std::string unit = SerialHex(cert.get());
    X509_NAME_add_entry_by_txt(name, "OU", MBSTRING_UTF8,
                               reinterpret_cast<const unsigned char*>(unit.c_str()), -1, -1, 0);
  }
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

namespace {

std::string IntegerHex(const ASN1_INTEGER* value) {
  BIGNUM* bn = ASN1_INTEGER_to_BN(value, nullptr);
  if (bn == nullptr) return "";
  char* hex = BN_bn2hex(bn);
  std::string out = hex != nullptr ? hex : "";
  OPENSSL_free(hex);
  BN_free(bn);
  return out;
}

}  // namespace

std::string SerialHex(const X509* cert) { return IntegerHex(X509_get0_serialNumber(cert)); }

int64_t NotAfterUnix(const X509* cert) { return AsnTimeUnix(X509_get0_notAfter(cert)); }
int64_t NotBeforeUnix(const X509* cert) { return AsnTimeUnix(X509_get0_notBefore(cert)); }

namespace {

// One CRL entry: the serial (hex) revoked at a time; false on a bad serial.
bool AddRevoked(X509_CRL* crl, const Revocation& r) {
  BIGNUM* bn = nullptr;
  if (BN_hex2bn(&bn, r.serial_hex.c_str()) == 0) return false;
  ASN1_INTEGER* serial = BN_to_ASN1_INTEGER(bn, nullptr);
  BN_free(bn);
  ASN1_TIME* when = ASN1_TIME_set(nullptr, static_cast<time_t>(r.revoked_unix_s));
  X509_REVOKED* entry = X509_REVOKED_new();
  const bool ok = serial != nullptr && when != nullptr && entry != nullptr &&
                  X509_REVOKED_set_serialNumber(entry, serial) == 1 &&
                  X509_REVOKED_set_revocationDate(entry, when) == 1 && X509_CRL_add0_revoked(crl, entry) == 1;
  if (!ok) X509_REVOKED_free(entry);  // added entries belong to the CRL
  ASN1_INTEGER_free(serial);
  ASN1_TIME_free(when);
  return ok;
}

}  // namespace

CrlPtr MakeCrl(X509* ca, EVP_PKEY* ca_key, const std::vector<Revocation>& revoked, int64_t this_update_unix_s,
               int64_t next_update_unix_s, uint64_t number) {
  CrlPtr crl(X509_CRL_new());
  if (!crl || X509_CRL_set_version(crl.get(), 1) != 1 ||  // v2: extensions
      X509_CRL_set_issuer_name(crl.get(), X509_get_subject_name(ca)) != 1) {
    return nullptr;
  }
  ASN1_TIME* last = ASN1_TIME_set(nullptr, static_cast<time_t>(this_update_unix_s));
  ASN1_TIME* next = ASN1_TIME_set(nullptr, static_cast<time_t>(next_update_unix_s));
  const bool dated = last != nullptr && next != nullptr && X509_CRL_set1_lastUpdate(crl.get(), last) == 1 &&
                     X509_CRL_set1_nextUpdate(crl.get(), next) == 1;
  ASN1_TIME_free(last);
  ASN1_TIME_free(next);
  if (!dated) return nullptr;
  for (const auto& r : revoked) {
    if (!AddRevoked(crl.get(), r)) return nullptr;
  }
  ASN1_INTEGER* n = ASN1_INTEGER_new();
  const bool numbered = n != nullptr && ASN1_INTEGER_set_uint64(n, number) == 1 &&
                        X509_CRL_add1_ext_i2d(crl.get(), NID_crl_number, n, 0, 0) == 1;
  ASN1_INTEGER_free(n);
  if (!numbered || X509_CRL_sort(crl.get()) != 1) return nullptr;
  if (X509_CRL_sign(crl.get(), ca_key, EVP_sha256()) == 0) return nullptr;
  return crl;
}

CrlPtr ParseCrl(const std::string& pem) {
  auto bio = MemBio(pem);
  return CrlPtr(PEM_read_bio_X509_CRL(bio.get(), nullptr, nullptr, nullptr));
}

std::string CrlPem(X509_CRL* crl) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_X509_CRL(bio.get(), crl) != 1) return "";
  return BioText(bio.get());
}

int64_t CrlLastUpdateUnix(const X509_CRL* crl) {
  const ASN1_TIME* last = X509_CRL_get0_lastUpdate(crl);
  return last == nullptr ? 0 : AsnTimeUnix(last);
}

std::vector<Revocation> CrlEntries(X509_CRL* crl) {
  std::vector<Revocation> out;
  STACK_OF(X509_REVOKED)* entries = X509_CRL_get_REVOKED(crl);
  for (int i = 0; entries != nullptr && i < sk_X509_REVOKED_num(entries); ++i) {
    const X509_REVOKED* entry = sk_X509_REVOKED_value(entries, i);
    Revocation r;
    r.serial_hex = IntegerHex(X509_REVOKED_get0_serialNumber(entry));
    r.revoked_unix_s = AsnTimeUnix(X509_REVOKED_get0_revocationDate(entry));
    out.push_back(std::move(r));
  }
  return out;
}

uint64_t CrlNumber(X509_CRL* crl) {
  auto* n = static_cast<ASN1_INTEGER*>(X509_CRL_get_ext_d2i(crl, NID_crl_number, nullptr, nullptr));
  uint64_t value = 0;
  if (n != nullptr && ASN1_INTEGER_get_uint64(&value, n) != 1) value = 0;
  ASN1_INTEGER_free(n);
  return value;
}

int64_t CrlNextUpdateUnix(const X509_CRL* crl) {
  const ASN1_TIME* next = X509_CRL_get0_nextUpdate(crl);
  return next == nullptr ? 0 : AsnTimeUnix(next);
}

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

}  // namespace rover::security

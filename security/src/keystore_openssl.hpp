#pragma once
// The keystore's OpenSSL side (internal): owning pointers for libcrypto's objects and
// the certificate, key and S/MIME helpers the keystore operations are made of. The
// bool-returning helpers leave the reason on OpenSSL's error queue (OpenSslError);
// the loaders append a Problem naming the file instead.
#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rover/security/keystore.hpp"

namespace rover::security {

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
using CrlPtr = std::unique_ptr<X509_CRL, FreeWith<X509_CRL_free>>;

/// The oldest OpenSSL error on this thread's queue (and clears the queue), for messages.
[[nodiscard]] std::string OpenSslError();

/// A file problem's reason without the path ReadFile puts before it (a Problem
/// carries the path beside its reason).
[[nodiscard]] std::string Reason(const Status& status, const std::string& path);

/// PEM text -> certificate / private key; nullptr when it does not parse.
[[nodiscard]] CertPtr ParseCert(const std::string& pem);
[[nodiscard]] KeyPtr ParseKey(const std::string& pem);
/// Loads a certificate; nullptr with a Problem for `path` appended.
[[nodiscard]] CertPtr LoadCert(const std::string& path, std::vector<Problem>* problems);

/// Certificate / private key (unencrypted) -> PEM text.
[[nodiscard]] std::string CertPem(X509* cert);
[[nodiscard]] std::string KeyPem(EVP_PKEY* key);
/// The name as RFC 2253 text ("CN=vehicle,OU=3F2A...,O=roverlink"), as Fast DDS
/// compares subjects.
[[nodiscard]] std::string NameRfc2253(const X509_NAME* name);

/// "not valid before/after ..." when `now_unix_s` is outside the certificate's window.
[[nodiscard]] std::string DateProblem(X509* cert, int64_t now_unix_s);

/// A fresh EC P-256 key pair; nullptr on failure.
[[nodiscard]] KeyPtr NewKey();
/// A certificate for `key` named CN=<common_name>, O=<organization> (and, unless a CA,
/// OU=<its serial>); self-signed
/// when `issuer` is null (a CA), else signed by `issuer`/`issuer_key`.
[[nodiscard]] CertPtr MakeCert(const std::string& common_name, const std::string& organization, EVP_PKEY* key,
                               X509* issuer, EVP_PKEY* issuer_key, const Validity& validity, bool is_ca);

/// The certificate's serial number as upper-case hex ("3F2A...").
[[nodiscard]] std::string SerialHex(const X509* cert);
/// Seconds since the epoch of the certificate's notAfter.
[[nodiscard]] int64_t NotAfterUnix(const X509* cert);
[[nodiscard]] int64_t NotBeforeUnix(const X509* cert);

/// A v2 CRL issued by `ca` listing `revoked`, valid [this_update, next_update],
/// carrying `number` as its CRL number; nullptr on failure.
[[nodiscard]] CrlPtr MakeCrl(X509* ca, EVP_PKEY* ca_key, const std::vector<Revocation>& revoked,
                             int64_t this_update_unix_s, int64_t next_update_unix_s, uint64_t number);
[[nodiscard]] CrlPtr ParseCrl(const std::string& pem);
[[nodiscard]] std::string CrlPem(X509_CRL* crl);
/// The CRL's entries, its number (0 when it has none) and its nextUpdate.
[[nodiscard]] std::vector<Revocation> CrlEntries(X509_CRL* crl);
[[nodiscard]] uint64_t CrlNumber(X509_CRL* crl);
[[nodiscard]] int64_t CrlNextUpdateUnix(const X509_CRL* crl);
[[nodiscard]] int64_t CrlLastUpdateUnix(const X509_CRL* crl);

/// Signs `text` as a detached S/MIME text document (what `openssl smime -sign -text`
/// writes and what DDS Security's builtin access control reads).
[[nodiscard]] bool SignSmime(const std::string& text, X509* cert, EVP_PKEY* key, std::string* out);

/// A store trusting `ca` alone, verifying at `now_unix_s`.
[[nodiscard]] StorePtr StoreWith(X509* ca, int64_t now_unix_s);

/// Verifies an S/MIME document against the permissions CA; its content on success.
[[nodiscard]] bool VerifySmime(const std::string& path, X509* ca, int64_t now_unix_s, std::string* content,
                               std::vector<Problem>* problems);

}  // namespace rover::security

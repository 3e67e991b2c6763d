// The public-key material of a DDS Security set-up: EC P-256 keys, a self-signed CA,
// identity certificates it signs, and S/MIME signatures of XML documents (what
// `openssl smime -sign -text` writes). Files only; nothing DDS-typed.
#pragma once

#include <string>

#include "common/security/openssl_handles.h"
#include "common/status.h"

namespace dpw::security {

// A certificate with its private key. Move-only.
struct KeyPair {
  X509Ptr cert;
  PKeyPtr key;
};

// Returns a fresh EC P-256 private key.
StatusOr<PKeyPtr> NewEcKey();

// Returns a self-signed CA certificate (basicConstraints CA:TRUE) with a new key, subject
// O=`org`, CN=`common_name`, valid from now for `days` days.
StatusOr<KeyPair> MakeCa(const std::string& org, const std::string& common_name, int days);

// Returns a certificate for subject O=`org`, OU=`unit`, CN=`common_name` with a new key,
// signed by `ca`, valid from now for `days` days (never past the CA's end).
StatusOr<KeyPair> MakeIdentity(const KeyPair& ca, const std::string& org, const std::string& unit,
                               const std::string& common_name, int days);

// Returns the subject of `cert` in RFC 2253 form (`CN=a,OU=b,O=c`), as DDS Security
// permissions documents must name it.
std::string SubjectRfc2253(X509* cert);

// Returns `text` signed by `ca` as a detached S/MIME message with a text/plain part
// (PKCS7_TEXT | PKCS7_DETACHED, like `openssl smime -sign -text`).
StatusOr<std::string> SignSmime(const KeyPair& ca, const std::string& text);

// Returns the PEM text of `cert`.
StatusOr<std::string> CertPem(X509* cert);
// Returns the unencrypted PKCS#8 PEM text of `key`.
StatusOr<std::string> KeyPem(EVP_PKEY* key);

// Reads a CA certificate and its key from PEM files.
StatusOr<KeyPair> LoadKeyPair(const std::string& cert_path, const std::string& key_path);

// Verifies that `cert_path` is signed by the CA in `ca_path` and valid now; ok or
// Corruption naming the reason.
Status VerifyCert(const std::string& ca_path, const std::string& cert_path);
// Verifies that the S/MIME file `p7s_path` is signed by the CA in `ca_path`; returns the
// signed text.
StatusOr<std::string> VerifySmime(const std::string& ca_path, const std::string& p7s_path);

}  // namespace dpw::security

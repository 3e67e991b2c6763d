#include "common/security/pki.h"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509v3.h>

#include <cstdint>

namespace dpw::security {

std::string OpenSslError(const std::string& what) {
  const unsigned long e = ERR_get_error();
  char buf[256] = "unknown OpenSSL error";
  if (e != 0) ERR_error_string_n(e, buf, sizeof buf);
  ERR_clear_error();
  return what + ": " + buf;
}

namespace {

Status Fail(const std::string& what) { return Status::Internal(OpenSslError(what)); }

// Returns the bytes a memory BIO holds.
std::string BioText(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, static_cast<size_t>(n)) : std::string();
}

// Sets `x`'s serial (random, positive), validity (now .. now + days, capped at
// `not_after` when given), subject and public key.
Status Fill(X509* x, EVP_PKEY* key, const std::string& org, const std::string& unit,
            const std::string& cn, int days, const ASN1_TIME* not_after) {
  uint64_t serial = 0;
  if (RAND_bytes(reinterpret_cast<unsigned char*>(&serial), sizeof serial) != 1)
    return Fail("random serial");
  serial = (serial >> 1) | 1;  // positive, non-zero
  if (X509_set_version(x, 2) != 1 || ASN1_INTEGER_set_uint64(X509_get_serialNumber(x), serial) != 1)
    return Fail("certificate serial");
  if (!X509_gmtime_adj(X509_getm_notBefore(x), -60) ||
      !X509_time_adj_ex(X509_getm_notAfter(x), days, 0, nullptr))
    return Fail("certificate validity");
  if (not_after && ASN1_TIME_compare(X509_get0_notAfter(x), not_after) > 0 &&
      X509_set1_notAfter(x, not_after) != 1)
    return Fail("certificate validity");
  X509_NAME* name = X509_get_subject_name(x);
  auto add = [&](const char* field, const std::string& v) {
    return v.empty() || X509_NAME_add_entry_by_txt(
                            name, field, MBSTRING_UTF8,
                            reinterpret_cast<const unsigned char*>(v.c_str()), -1, -1, 0) == 1;
  };
  if (!add("O", org) || !add("OU", unit) || !add("CN", cn)) return Fail("certificate subject");
  if (X509_set_pubkey(x, key) != 1) return Fail("certificate key");
  return Status::Ok();
}

// Adds extension `nid` with `value` (openssl.cnf syntax) to `x`, issued by `issuer`.
Status AddExt(X509* x, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, x, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (!ext) return Fail(std::string("certificate extension ") + value);
  const int ok = X509_add_ext(x, ext, -1);
  X509_EXTENSION_free(ext);
  return ok == 1 ? Status::Ok() : Fail(std::string("certificate extension ") + value);
}

}  // namespace

StatusOr<PKeyPtr> NewEcKey() {
  PKeyPtr key(EVP_EC_gen("P-256"));
  if (!key) return Fail("EC P-256 key generation");
  return key;
}

StatusOr<KeyPair> MakeCa(const std::string& org, const std::string& common_name, int days) {
  auto key = NewEcKey();
  if (!key.ok()) return key.status();
  KeyPair ca{X509Ptr(X509_new()), std::move(key).value()};
  if (!ca.cert) return Fail("X509_new");
  X509* x = ca.cert.get();
  if (Status s = Fill(x, ca.key.get(), org, "", common_name, days, nullptr); !s.ok()) return s;
  if (X509_set_issuer_name(x, X509_get_subject_name(x)) != 1) return Fail("CA issuer");
  for (auto [nid, v] : {std::pair{NID_basic_constraints, "critical,CA:TRUE"},
                        std::pair{NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature"},
                        std::pair{NID_subject_key_identifier, "hash"}})
    if (Status s = AddExt(x, x, nid, v); !s.ok()) return s;
  if (X509_sign(x, ca.key.get(), EVP_sha256()) <= 0) return Fail("signing the CA certificate");
  return ca;
}

StatusOr<KeyPair> MakeIdentity(const KeyPair& ca, const std::string& org, const std::string& unit,
                               const std::string& common_name, int days) {
  auto key = NewEcKey();
  if (!key.ok()) return key.status();
  KeyPair id{X509Ptr(X509_new()), std::move(key).value()};
  if (!id.cert) return Fail("X509_new");
  X509* x = id.cert.get();
  if (Status s =
          Fill(x, id.key.get(), org, unit, common_name, days, X509_get0_notAfter(ca.cert.get()));
      !s.ok())
    return s;
  if (X509_set_issuer_name(x, X509_get_subject_name(ca.cert.get())) != 1)
    return Fail("certificate issuer");
  for (auto [nid, v] : {std::pair{NID_basic_constraints, "CA:FALSE"},
                        std::pair{NID_key_usage, "critical,digitalSignature,keyAgreement"},
                        std::pair{NID_authority_key_identifier, "keyid"}})
    if (Status s = AddExt(x, ca.cert.get(), nid, v); !s.ok()) return s;
  if (X509_sign(x, ca.key.get(), EVP_sha256()) <= 0)
    return Fail("signing the identity certificate");
  return id;
}

std::string SubjectRfc2253(X509* cert) {
  BioPtr b(BIO_new(BIO_s_mem()));
  if (!b || X509_NAME_print_ex(b.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253) < 0)
    return "";
  return BioText(b.get());
}

StatusOr<std::string> SignSmime(const KeyPair& ca, const std::string& text) {
  constexpr int kFlags = PKCS7_TEXT | PKCS7_DETACHED;
  BioPtr in(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (!in) return Fail("BIO_new_mem_buf");
  Pkcs7Ptr p7(PKCS7_sign(ca.cert.get(), ca.key.get(), nullptr, in.get(), kFlags));
  if (!p7) return Fail("PKCS7_sign");
  BioPtr again(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!again || !out || SMIME_write_PKCS7(out.get(), p7.get(), again.get(), kFlags) != 1)
    return Fail("SMIME_write_PKCS7");
  return BioText(out.get());
}

StatusOr<std::string> CertPem(X509* cert) {
  BioPtr b(BIO_new(BIO_s_mem()));
  if (!b || PEM_write_bio_X509(b.get(), cert) != 1) return Fail("writing a certificate");
  return BioText(b.get());
}

StatusOr<std::string> KeyPem(EVP_PKEY* key) {
  BioPtr b(BIO_new(BIO_s_mem()));
  if (!b || PEM_write_bio_PrivateKey(b.get(), key, nullptr, nullptr, 0, nullptr, nullptr) != 1)
    return Fail("writing a private key");
  return BioText(b.get());
}

namespace {

StatusOr<X509Ptr> ReadCert(const std::string& path) {
  BioPtr b(BIO_new_file(path.c_str(), "r"));
  if (!b) return Status::IoError(OpenSslError("cannot read " + path));
  X509Ptr c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) return Status::Corruption(OpenSslError(path + " is not a PEM certificate"));
  return c;
}

// Returns a store trusting the CA certificate at `ca_path` alone.
StatusOr<X509StorePtr> StoreOf(const std::string& ca_path) {
  auto ca = ReadCert(ca_path);
  if (!ca.ok()) return ca.status();
  X509StorePtr store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), ca->get()) != 1) return Fail("X509_STORE");
  return store;
}

}  // namespace

StatusOr<KeyPair> LoadKeyPair(const std::string& cert_path, const std::string& key_path) {
  auto cert = ReadCert(cert_path);
  if (!cert.ok()) return cert.status();
  BioPtr b(BIO_new_file(key_path.c_str(), "r"));
  if (!b) return Status::IoError(OpenSslError("cannot read " + key_path));
  PKeyPtr key(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!key) return Status::Corruption(OpenSslError(key_path + " is not a PEM private key"));
  if (X509_check_private_key(cert->get(), key.get()) != 1)
    return Status::Corruption(key_path + " is not the key of " + cert_path);
  return KeyPair{std::move(cert).value(), std::move(key)};
}

Status VerifyCert(const std::string& ca_path, const std::string& cert_path) {
  auto store = StoreOf(ca_path);
  if (!store.ok()) return store.status();
  auto cert = ReadCert(cert_path);
  if (!cert.ok()) return cert.status();
  std::unique_ptr<X509_STORE_CTX, OpenSslDeleter<X509_STORE_CTX, X509_STORE_CTX_free>> ctx(
      X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store->get(), cert->get(), nullptr) != 1)
    return Fail("X509_STORE_CTX");
  if (X509_verify_cert(ctx.get()) != 1)
    return Status::Corruption(cert_path + ": " +
                              X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())));
  return Status::Ok();
}

StatusOr<std::string> VerifySmime(const std::string& ca_path, const std::string& p7s_path) {
  auto store = StoreOf(ca_path);
  if (!store.ok()) return store.status();
  BioPtr in(BIO_new_file(p7s_path.c_str(), "r"));
  if (!in) return Status::IoError(OpenSslError("cannot read " + p7s_path));
  BIO* content_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &content_raw));
  BioPtr content(content_raw);
  if (!p7) return Status::Corruption(OpenSslError(p7s_path + " is not an S/MIME message"));
  BioPtr out(BIO_new(BIO_s_mem()));
  if (!out ||
      PKCS7_verify(p7.get(), nullptr, store->get(), content.get(), out.get(), PKCS7_TEXT) != 1)
    return Status::Corruption(OpenSslError(p7s_path + ": signature does not verify"));
  return BioText(out.get());
}

}  // namespace dpw::security

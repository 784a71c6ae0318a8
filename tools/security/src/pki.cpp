#include "coflow/security/pki.hpp"

#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509v3.h>

#include <ctime>

#include "coflow/dds/openssl_ptr.hpp"

namespace coflow::security {

namespace {

using dds::OpenSslPtr;

using Bio = OpenSslPtr<BIO, BIO_free_all>;
using Pkcs7 = OpenSslPtr<PKCS7, PKCS7_free>;
using Crl = OpenSslPtr<X509_CRL, X509_CRL_free>;
using Bn = OpenSslPtr<BIGNUM, BN_free>;
using Asn1Int = OpenSslPtr<ASN1_INTEGER, ASN1_INTEGER_free>;
using Asn1Time = OpenSslPtr<ASN1_TIME, ASN1_TIME_free>;

[[noreturn]] void fail(const std::string& what) {
  const unsigned long e = ERR_peek_last_error();
  const char* reason = e == 0 ? nullptr : ERR_reason_error_string(e);
  ERR_clear_error();
  throw PkiError(what + (reason != nullptr ? std::string(" (") + reason + ")" : std::string()));
}

Bio memory_bio(const std::string& s) {
  return Bio(BIO_new_mem_buf(s.data(), static_cast<int>(s.size())));
}

std::string bio_text(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

void add_name_entry(X509_NAME* name, const char* field, const std::string& value) {
  if (X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8,
                                 reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1,
                                 0) != 1) {
    fail(std::string("cannot set ") + field + "=" + value);
  }
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr) fail(std::string("cannot make extension ") + OBJ_nid2sn(nid) + "=" + value);
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  if (ok != 1) fail(std::string("cannot add extension ") + OBJ_nid2sn(nid));
}

// 127 random bits: unique serials without a counter file (RFC 5280: positive, <= 20 bytes).
void set_random_serial(X509* cert) {
  unsigned char bytes[16];
  if (RAND_bytes(bytes, sizeof(bytes)) != 1) fail("no random bytes for a serial number");
  bytes[0] &= 0x7f;
  bytes[0] |= 0x01;  // never a leading zero byte
  Bn bn(BN_bin2bn(bytes, sizeof(bytes), nullptr));
  if (!bn || BN_to_ASN1_INTEGER(bn.get(), X509_get_serialNumber(cert)) == nullptr)
    fail("cannot set a serial number");
}

}  // namespace

Key generate_key() {
  Key key(EVP_EC_gen("P-256"));
  if (!key) fail("cannot generate an EC P-256 key");
  return key;
}

Certificate make_certificate(const CertificateSpec& spec, EVP_PKEY* key, X509* issuer,
                             EVP_PKEY* issuer_key) {
  Certificate cert(X509_new());
  if (!cert) fail("cannot allocate a certificate");
  X509_set_version(cert.get(), 2);  // v3
  set_random_serial(cert.get());
  X509_NAME* name = X509_get_subject_name(cert.get());
  add_name_entry(name, "O", "coflow");
  add_name_entry(name, "OU", spec.organization_unit);
  add_name_entry(name, "CN", spec.common_name);
  X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : name);
  if (X509_gmtime_adj(X509_getm_notBefore(cert.get()), static_cast<long>(spec.not_before_s)) ==
          nullptr ||
      X509_gmtime_adj(X509_getm_notAfter(cert.get()), static_cast<long>(spec.not_after_s)) ==
          nullptr) {
    fail("cannot set the validity");
  }
  X509_set_pubkey(cert.get(), key);
  X509* signer = issuer != nullptr ? issuer : cert.get();
  if (spec.ca) {
    add_extension(cert.get(), signer, NID_basic_constraints, "critical,CA:TRUE,pathlen:0");
    // digitalSignature too: the CA itself signs the governance and permissions documents,
    // and S/MIME verification checks its key usage for that.
    add_extension(cert.get(), signer, NID_key_usage,
                  "critical,keyCertSign,cRLSign,digitalSignature");
  } else {
    add_extension(cert.get(), signer, NID_basic_constraints, "critical,CA:FALSE");
    add_extension(cert.get(), signer, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  add_extension(cert.get(), signer, NID_subject_key_identifier, "hash");
  add_extension(cert.get(), signer, NID_authority_key_identifier, "keyid:always");
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) <= 0) {
    fail("cannot sign the certificate of " + spec.common_name);
  }
  return cert;
}

std::string to_pem(X509* cert) {
  Bio b(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_X509(b.get(), cert) != 1) fail("cannot write a certificate");
  return bio_text(b.get());
}

std::string to_pem(EVP_PKEY* private_key) {
  Bio b(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_PrivateKey(b.get(), private_key, nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    fail("cannot write a private key");
  }
  return bio_text(b.get());
}

Certificate certificate_from_pem(const std::string& pem, const std::string& origin) {
  Bio b = memory_bio(pem);
  Certificate c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) fail(origin + ": not a PEM certificate");
  return c;
}

Key private_key_from_pem(const std::string& pem, const std::string& origin) {
  Bio b = memory_bio(pem);
  pem_password_cb* no_prompt = [](char*, int, int, void*) { return -1; };
  Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, no_prompt, nullptr));
  if (!k) fail(origin + ": not a PEM private key without a passphrase");
  return k;
}

std::string smime_sign(const std::string& text, X509* signer, EVP_PKEY* signer_key) {
  // The flags `openssl smime -sign -text` uses for S/MIME output: detached (clear-signed),
  // text (a text/plain MIME part, CRLF line ends), streamed.
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Bio in = memory_bio(text);
  Pkcs7 p7(PKCS7_sign(signer, signer_key, nullptr, in.get(), flags));
  if (!p7) fail("cannot sign a document");
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1)
    fail("cannot write an S/MIME document");
  return bio_text(out.get());
}

std::string serial_hex(X509* cert) {
  Bn bn(ASN1_INTEGER_to_BN(X509_get0_serialNumber(cert), nullptr));
  char* hex = bn ? BN_bn2hex(bn.get()) : nullptr;
  if (hex == nullptr) fail("cannot read a serial number");
  std::string s(hex);
  OPENSSL_free(hex);
  return s;
}

std::string make_crl(X509* ca, EVP_PKEY* ca_key,
                     const std::vector<std::string>& revoked_serials_hex) {
  Crl crl(X509_CRL_new());
  if (!crl) fail("cannot allocate a CRL");
  X509_CRL_set_version(crl.get(), 1);  // v2
  X509_CRL_set_issuer_name(crl.get(), X509_get_subject_name(ca));
  Asn1Time now(ASN1_TIME_new());
  X509_gmtime_adj(now.get(), 0);
  X509_CRL_set1_lastUpdate(crl.get(), now.get());
  // Valid as long as the CA: a CRL past its next update makes OpenSSL refuse every
  // certificate, which would ground the team at an unexpected moment.
  X509_CRL_set1_nextUpdate(crl.get(), X509_get0_notAfter(ca));
  for (const std::string& hex : revoked_serials_hex) {
    BIGNUM* raw = nullptr;
    if (BN_hex2bn(&raw, hex.c_str()) == 0) fail("bad serial number " + hex);
    Bn bn(raw);
    Asn1Int serial(BN_to_ASN1_INTEGER(bn.get(), nullptr));
    X509_REVOKED* r = X509_REVOKED_new();
    X509_REVOKED_set_serialNumber(r, serial.get());
    X509_REVOKED_set_revocationDate(r, now.get());
    if (X509_CRL_add0_revoked(crl.get(), r) != 1) {
      X509_REVOKED_free(r);
      fail("cannot add serial " + hex + " to the CRL");
    }
  }
  X509_CRL_sort(crl.get());
  if (X509_CRL_sign(crl.get(), ca_key, EVP_sha256()) <= 0) fail("cannot sign the CRL");
  Bio b(BIO_new(BIO_s_mem()));
  if (PEM_write_bio_X509_CRL(b.get(), crl.get()) != 1) fail("cannot write the CRL");
  return bio_text(b.get());
}

std::vector<std::string> crl_serials(const std::string& pem, const std::string& origin) {
  Bio b = memory_bio(pem);
  Crl crl(PEM_read_bio_X509_CRL(b.get(), nullptr, nullptr, nullptr));
  if (!crl) fail(origin + ": not a PEM CRL");
  std::vector<std::string> out;
  STACK_OF(X509_REVOKED)* revoked = X509_CRL_get_REVOKED(crl.get());
  for (int i = 0; i < sk_X509_REVOKED_num(revoked); ++i) {
    Bn bn(ASN1_INTEGER_to_BN(X509_REVOKED_get0_serialNumber(sk_X509_REVOKED_value(revoked, i)),
                             nullptr));
    char* hex = bn ? BN_bn2hex(bn.get()) : nullptr;
    if (hex == nullptr) fail(origin + ": unreadable serial number");
    out.emplace_back(hex);
    OPENSSL_free(hex);
  }
  return out;
}

std::string not_after_text(X509* cert) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(X509_get0_notAfter(cert), &tm) != 1) fail("cannot read a validity end");
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

}  // namespace coflow::security

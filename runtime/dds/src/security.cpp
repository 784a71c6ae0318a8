#include "coflow/dds/security.hpp"

#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <tinyxml2.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "coflow/dds/openssl_ptr.hpp"
#include "coflow/dds/participant.hpp"

namespace coflow::dds {

namespace fs = std::filesystem;

namespace {

using X509Ptr = OpenSslPtr<X509, X509_free>;
using CrlPtr = OpenSslPtr<X509_CRL, X509_CRL_free>;
using KeyPtr = OpenSslPtr<EVP_PKEY, EVP_PKEY_free>;
using StorePtr = OpenSslPtr<X509_STORE, X509_STORE_free>;
using StoreCtxPtr = OpenSslPtr<X509_STORE_CTX, X509_STORE_CTX_free>;
using BioPtr = OpenSslPtr<BIO, BIO_free_all>;
using Pkcs7Ptr = OpenSslPtr<PKCS7, PKCS7_free>;

[[noreturn]] void fail(const std::string& file, const std::string& problem) {
  throw DdsError("coflow: security: " + file + ": " + problem);
}

// The newest OpenSSL error as text (one line), and the queue cleared.
std::string ssl_error() {
  const unsigned long e = ERR_peek_last_error();
  std::string s = e == 0                                  ? std::string("no OpenSSL detail")
                  : ERR_reason_error_string(e) != nullptr ? ERR_reason_error_string(e)
                                                          : "OpenSSL error " + std::to_string(e);
  ERR_clear_error();
  return s;
}

// Reads a whole (small) file, naming what is wrong with it.
std::string read_file(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    fail(path, errno == ENOENT ? std::string("missing")
                               : std::string("unreadable: ") + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) fail(path, "not a regular file");
  if (st.st_size > (1 << 20))
    fail(path, "larger than 1 MiB: not a certificate, key or signed document");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("unreadable: ") + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail(path, "unreadable");
  return s.str();
}

BioPtr memory_bio(const std::string& data) {
  return BioPtr(BIO_new_mem_buf(data.data(), static_cast<int>(data.size())));
}

std::string time_text(const ASN1_TIME* t) {
  std::tm tm{};
  if (t == nullptr || ASN1_TIME_to_tm(t, &tm) != 1) return "an unreadable date";
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

X509Ptr load_certificate(const std::string& path) {
  const std::string pem = read_file(path);
  BioPtr bio = memory_bio(pem);
  X509Ptr cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) {
    ERR_clear_error();
    fail(path, "not a PEM certificate");
  }
  return cert;
}

void check_validity(const std::string& path, X509* cert) {
  if (X509_cmp_current_time(X509_get0_notBefore(cert)) >= 0) {
    fail(path, "not valid before " + time_text(X509_get0_notBefore(cert)));
  }
  if (X509_cmp_current_time(X509_get0_notAfter(cert)) <= 0) {
    fail(path, "expired on " + time_text(X509_get0_notAfter(cert)));
  }
}

// Fast DDS 2.9 accepts only these two signature algorithms (PKIDH.cpp).
void check_signature_algorithm(const std::string& path, X509* cert) {
  const int nid = X509_get_signature_nid(cert);
  if (nid != NID_ecdsa_with_SHA256 && nid != NID_sha256WithRSAEncryption) {
    fail(path, std::string("signed with ") + OBJ_nid2sn(nid) +
                   "; Fast DDS 2.9 accepts ecdsa-with-SHA256 or sha256WithRSAEncryption");
  }
}

std::string name_rfc2253(X509_NAME* name) {
  BioPtr bio(BIO_new(BIO_s_mem()));
  // The flags Fast DDS 2.9 prints subjects with (PKIDH.cpp), so that both agree.
  X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// A signed document's text, or a one-line failure naming it.
std::string verified_content(const std::string& path, X509* ca) {
  const std::string smime = read_file(path);
  BioPtr in = memory_bio(smime);
  BIO* indata_raw = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &indata_raw));
  BioPtr indata(indata_raw);
  if (!p7) {
    ERR_clear_error();
    fail(path, "not an S/MIME signed document");
  }
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  BioPtr out(BIO_new(BIO_s_mem()));
  // As Fast DDS verifies it (Permissions.cpp): any signer chaining to the CA, text mode.
  if (PKCS7_verify(p7.get(), nullptr, store.get(), indata.get(), out.get(), PKCS7_TEXT) != 1) {
    fail(path, "signature does not verify against the CA (tampered, or signed by another CA: " +
                   ssl_error() + ")");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

// DDS Security domain sets as Fast DDS 2.9 reads them (CommonParser.cpp): <id>N</id> is
// one domain; <id_range> min..max, where a missing max reads as "min only".
bool domain_in(const tinyxml2::XMLElement* domains, int domain_id) {
  if (domains == nullptr) return false;
  const auto id = static_cast<unsigned>(domain_id);
  for (const auto* e = domains->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    unsigned lo = 0;
    unsigned hi = 0;
    if (std::strcmp(e->Name(), "id") == 0) {
      if (e->QueryUnsignedText(&lo) == tinyxml2::XML_SUCCESS && lo == id) return true;
    } else if (std::strcmp(e->Name(), "id_range") == 0) {
      if (const auto* mn = e->FirstChildElement("min")) mn->QueryUnsignedText(&lo);
      if (const auto* mx = e->FirstChildElement("max")) mx->QueryUnsignedText(&hi);
      if (hi == 0 ? id == lo : (id >= lo && id <= hi)) return true;
    }
  }
  return false;
}

std::string text_of(const tinyxml2::XMLElement* parent, const char* child) {
  const auto* e = parent == nullptr ? nullptr : parent->FirstChildElement(child);
  const char* t = e == nullptr ? nullptr : e->GetText();
  std::string s = t == nullptr ? std::string() : std::string(t);
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto en = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, en - b + 1);
}

void check_governance(const std::string& path, const std::string& xml, int domain_id) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    fail(path, "signed text is not XML");
  const auto* rules = doc.RootElement() == nullptr
                          ? nullptr
                          : doc.RootElement()->FirstChildElement("domain_access_rules");
  if (rules == nullptr) fail(path, "no <dds><domain_access_rules>");
  // Fast DDS applies the first rule that covers the domain; with none, the participant
  // would run with every protection off.
  for (const auto* r = rules->FirstChildElement("domain_rule"); r != nullptr;
       r = r->NextSiblingElement("domain_rule")) {
    if (!domain_in(r->FirstChildElement("domains"), domain_id)) continue;
    const std::string join = text_of(r, "enable_join_access_control");
    if (join != "true" && join != "TRUE" && join != "1") {
      fail(path, "the rule for domain " + std::to_string(domain_id) +
                     " does not enable join access control: anyone could join");
    }
    const std::string rtps = text_of(r, "rtps_protection_kind");
    if (rtps.empty() || rtps == "NONE") {
      fail(path, "the rule for domain " + std::to_string(domain_id) +
                     " leaves RTPS messages unprotected");
    }
    return;
  }
  fail(path, "no domain_rule covers domain " + std::to_string(domain_id) +
                 ": Fast DDS would run it unprotected");
}

// "%Y-%m-%dT%H:%M:%S" read as Fast DDS 2.9 reads it (PermissionsParser.cpp: local time).
bool parse_time(const std::string& s, std::time_t& out) {
  std::tm tm{};
  std::istringstream in(s);
  in >> std::get_time(&tm, "%Y-%m-%dT%T");
  if (in.fail()) return false;
  out = std::mktime(&tm);
  return true;
}

void check_permissions(const std::string& path, const std::string& xml, const std::string& subject,
                       int domain_id) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    fail(path, "signed text is not XML");
  const auto* perms =
      doc.RootElement() == nullptr ? nullptr : doc.RootElement()->FirstChildElement("permissions");
  if (perms == nullptr) fail(path, "no <dds><permissions>");
  const std::time_t now = std::time(nullptr);
  std::string out_of_time;
  for (const auto* g = perms->FirstChildElement("grant"); g != nullptr;
       g = g->NextSiblingElement("grant")) {
    if (!same_subject(text_of(g, "subject_name"), subject)) continue;
    const auto* validity = g->FirstChildElement("validity");
    const std::string from = text_of(validity, "not_before");
    const std::string to = text_of(validity, "not_after");
    std::time_t t0 = 0;
    std::time_t t1 = 0;
    if (!parse_time(from, t0) || !parse_time(to, t1)) {
      fail(path, "the grant for '" + subject + "' has an unreadable validity");
    }
    if (now < t0 || now > t1) {
      out_of_time =
          "the grant for '" + subject + "' is valid from " + from + " to " + to + ", not now";
      continue;
    }
    for (const auto* rule = g->FirstChildElement("allow_rule"); rule != nullptr;
         rule = rule->NextSiblingElement("allow_rule")) {
      if (domain_in(rule->FirstChildElement("domains"), domain_id)) return;
    }
    fail(path,
         "the grant for '" + subject + "' allows nothing in domain " + std::to_string(domain_id));
  }
  if (!out_of_time.empty()) fail(path, out_of_time);
  fail(path, "no grant for '" + subject + "' (the subject of its identity certificate)");
}

// No passphrase prompt on a terminal, ever: coflow keys have none.
int no_passphrase(char*, int, int, void*) { return -1; }

}  // namespace

bool valid_identity_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string default_identity(const std::string& participant_name) {
  const std::string prefix = "coflow_";
  if (participant_name.compare(0, prefix.size(), prefix) == 0)
    return participant_name.substr(prefix.size());
  return participant_name;
}

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  if (!valid_identity_name(identity)) {
    throw DdsError("coflow: security: identity '" + identity +
                   "' is not a valid name ([A-Za-z0-9_-], at most 64)");
  }
  std::error_code ec;
  const fs::path d = fs::absolute(fs::path(dir), ec).lexically_normal();
  const fs::path id = d / kIdentitiesDir / identity;
  SecurityFiles f;
  f.dir = d.string();
  f.identity = identity;
  f.ca = (d / kCaFile).string();
  if (fs::exists(d / kCrlFile, ec)) f.crl = (d / kCrlFile).string();
  f.governance = (d / kGovernanceFile).string();
  f.certificate = (id / kCertificateFile).string();
  f.private_key = (id / kPrivateKeyFile).string();
  f.permissions = (id / kPermissionsFile).string();
  return f;
}

void check_security_files(const SecurityFiles& f, int domain_id) {
  struct stat st {};
  if (stat(f.dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    fail(f.dir, "not a security folder (make one with coflow security init)");
  }
  ERR_clear_error();
  // The CA: a self-signed CA certificate, valid now.
  X509Ptr ca = load_certificate(f.ca);
  check_validity(f.ca, ca.get());
  check_signature_algorithm(f.ca, ca.get());
  if (X509_check_ca(ca.get()) < 1) fail(f.ca, "not a CA certificate");
  {
    KeyPtr ca_pub(X509_get_pubkey(ca.get()));
    if (!ca_pub || X509_check_issued(ca.get(), ca.get()) != X509_V_OK ||
        X509_verify(ca.get(), ca_pub.get()) != 1) {
      ERR_clear_error();
      fail(f.ca, "not a self-signed CA certificate");
    }
  }
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  CrlPtr crl;
  if (!f.crl.empty()) {
    const std::string pem = read_file(f.crl);
    BioPtr bio = memory_bio(pem);
    crl.reset(PEM_read_bio_X509_CRL(bio.get(), nullptr, nullptr, nullptr));
    if (!crl) {
      ERR_clear_error();
      fail(f.crl, "not a PEM certificate revocation list");
    }
    KeyPtr ca_pub(X509_get_pubkey(ca.get()));
    if (X509_CRL_verify(crl.get(), ca_pub.get()) != 1) {
      ERR_clear_error();
      fail(f.crl, "not signed by " + f.ca);
    }
    const ASN1_TIME* next = X509_CRL_get0_nextUpdate(crl.get());
    if (next != nullptr && X509_cmp_current_time(next) <= 0) {
      fail(f.crl, "out of date since " + time_text(next) + " (every certificate would be refused)");
    }
    X509_STORE_add_crl(store.get(), crl.get());
  }

  // The identity: a certificate from that CA, valid now, not revoked, and its key.
  X509Ptr cert = load_certificate(f.certificate);
  check_validity(f.certificate, cert.get());
  check_signature_algorithm(f.certificate, cert.get());
  {
    StoreCtxPtr ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    // The flags Fast DDS 2.9 verifies identities with (PKIDH.cpp).
    X509_STORE_CTX_set_flags(ctx.get(), (crl ? X509_V_FLAG_CRL_CHECK : 0UL) |
                                            X509_V_FLAG_CHECK_SS_SIGNATURE |
                                            X509_V_FLAG_POLICY_CHECK);
    if (X509_verify_cert(ctx.get()) != 1) {
      const int err = X509_STORE_CTX_get_error(ctx.get());
      ERR_clear_error();
      if (err == X509_V_ERR_CERT_REVOKED) fail(f.certificate, "revoked (listed in " + f.crl + ")");
      if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY ||
          err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT || err == X509_V_ERR_CERT_SIGNATURE_FAILURE) {
        fail(f.certificate,
             "not issued by the CA in " + f.ca + " (" + X509_verify_cert_error_string(err) + ")");
      }
      fail(f.certificate, std::string("does not verify against ") + f.ca + ": " +
                              X509_verify_cert_error_string(err));
    }
  }
  {
    if (stat(f.private_key.c_str(), &st) == 0 && S_ISREG(st.st_mode) && (st.st_mode & 077) != 0) {
      char mode[8];
      std::snprintf(mode, sizeof(mode), "%04o", static_cast<unsigned>(st.st_mode & 07777));
      fail(f.private_key, std::string("readable by group or others (mode ") + mode +
                              "); a private key must be 0600 (chmod 600 it)");
    }
    const std::string pem = read_file(f.private_key);
    BioPtr bio = memory_bio(pem);
    KeyPtr key(PEM_read_bio_PrivateKey(bio.get(), nullptr, no_passphrase, nullptr));
    if (!key) {
      ERR_clear_error();
      fail(f.private_key, "not a PEM private key without a passphrase");
    }
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      fail(f.private_key, "does not belong to " + f.certificate);
    }
  }

  // The documents: signed by the CA, untouched, and saying what coflow relies on.
  check_governance(f.governance, verified_content(f.governance, ca.get()), domain_id);
  check_permissions(f.permissions, verified_content(f.permissions, ca.get()),
                    name_rfc2253(X509_get_subject_name(cert.get())), domain_id);
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& f) {
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  std::vector<std::pair<std::string, std::string>> p = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", "file://" + f.ca},
      {auth + "identity_certificate", "file://" + f.certificate},
      {auth + "private_key", "file://" + f.private_key},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", "file://" + f.ca},
      {access + "governance", "file://" + f.governance},
      {access + "permissions", "file://" + f.permissions},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  if (!f.crl.empty()) p.emplace_back(auth + "identity_crl", "file://" + f.crl);
  return p;
}

std::array<std::uint8_t, 6> expected_guid_prefix(const std::string& certificate_file) {
  X509Ptr cert = load_certificate(certificate_file);
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (X509_NAME_digest(X509_get_subject_name(cert.get()), EVP_sha256(), md, &len) != 1 || len < 6) {
    ERR_clear_error();
    fail(certificate_file, "cannot hash its subject name");
  }
  std::array<std::uint8_t, 6> p{};
  p[0] = static_cast<std::uint8_t>(0x80 | (md[0] >> 1));
  for (std::size_t i = 1; i < 6; ++i)
    p[i] = static_cast<std::uint8_t>((md[i - 1] << 7) | (md[i] >> 1));
  return p;
}

std::string certificate_subject(const std::string& certificate_file) {
  X509Ptr cert = load_certificate(certificate_file);
  return name_rfc2253(X509_get_subject_name(cert.get()));
}

bool same_subject(const std::string& a, const std::string& b) {
  auto fields = [](const std::string& s) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = s.find(',', start);
      std::string f =
          s.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const auto first = f.find_first_not_of(' ');
      const auto last = f.find_last_not_of(' ');
      out.push_back(first == std::string::npos ? std::string() : f.substr(first, last - first + 1));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return out;
  };
  return !a.empty() && fields(a) == fields(b);
}

}  // namespace coflow::dds

#include "coflow/security/folder.hpp"

#include <fcntl.h>
#include <openssl/x509.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "coflow/config/yaml_node.hpp"
#include "coflow/dds/security.hpp"
#include "coflow/scenario/scenario.hpp"
#include "coflow/security/documents.hpp"
#include "coflow/security/pki.hpp"
#include "coflow/security/policy.hpp"
#include "team.hpp"

namespace coflow::security {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifestMagic = "coflow-security 1";
constexpr std::int64_t kDay_s = 86400;
// Certificates start an hour back: an onboard computer whose clock is a little behind the
// one that made them must not find them "not yet valid".
constexpr std::int64_t kBackdate_s = 3600;
constexpr mode_t kKeyMode = 0600;
constexpr mode_t kPublicMode = 0644;
constexpr mode_t kDirMode = 0700;

[[noreturn]] void io_fail(const fs::path& p, const std::string& what) {
  throw std::runtime_error(p.string() + ": " + what + ": " + std::strerror(errno));
}

// Creates `p` (it must not exist) with exactly `mode`, so that a key is never readable by
// anyone else, not even for a moment (umask only removes bits; fchmod sets them all).
void write_new(const fs::path& p, const std::string& data, mode_t mode) {
  const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, mode);
  if (fd < 0) io_fail(p, "cannot create");
  bool ok = ::fchmod(fd, mode) == 0;
  std::size_t done = 0;
  while (ok && done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  if (::close(fd) != 0) ok = false;
  if (!ok) io_fail(p, "cannot write");
}

// Replaces `p` atomically (a process starting meanwhile sees the old file or the new).
void replace_file(const fs::path& p, const std::string& data, mode_t mode) {
  const fs::path tmp = p.string() + ".new-" + std::to_string(::getpid());
  ::unlink(tmp.c_str());
  write_new(tmp, data, mode);
  if (::rename(tmp.c_str(), p.c_str()) != 0) io_fail(p, "cannot replace");
}

void make_dir(const fs::path& p) {
  if (::mkdir(p.c_str(), kDirMode) != 0 && errno != EEXIST) io_fail(p, "cannot create folder");
  if (::chmod(p.c_str(), kDirMode) != 0) io_fail(p, "cannot chmod folder");
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) io_fail(p, "cannot read");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string utc_text(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

// The manifest: one "file <kind> <identity or -> <relative path>" line per file.
struct Entry {
  std::string kind;
  std::string identity;
  std::string path;
};

std::vector<Entry> read_manifest(const fs::path& dir) {
  const fs::path m = dir / dds::kManifestFile;
  std::ifstream in(m);
  std::string line;
  if (!in || !std::getline(in, line) || line != kManifestMagic) {
    throw UsageError(dir.string() + ": not a coflow security folder (no " +
                     std::string(dds::kManifestFile) + " made by coflow security init)");
  }
  std::vector<Entry> out;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    Entry e;
    if (!(s >> tag) || tag != "file" || !(s >> e.kind >> e.identity >> e.path)) continue;
    // Only plain relative paths inside the folder: a doctored manifest must not make
    // --force delete anything outside it.
    const fs::path rel(e.path);
    bool inside = !rel.is_absolute() && !e.path.empty();
    for (const auto& part : rel) inside = inside && part != ".." && part != ".";
    if (inside) out.push_back(e);
  }
  return out;
}

std::string manifest_text(const std::vector<Entry>& entries) {
  std::ostringstream m;
  m << kManifestMagic << "\n"
    << "# Written by coflow security (init, issue, revoke); it replaces only the files listed.\n"
    << "# Each onboard computer gets ca.pem, governance.p7s (and crl.pem when present) and the\n"
    << "# identities/<name>/ folder of each process it runs. ca_key.pem never leaves the\n"
    << "# operator's computer. docs/security.md.\n";
  for (const Entry& e : entries)
    m << "file " << e.kind << ' ' << e.identity << ' ' << e.path << "\n";
  return m.str();
}

// The OU every certificate of this folder carries (the team), read from its CA.
std::string team_unit(X509* ca) {
  X509_NAME* name = X509_get_subject_name(ca);
  const int i = X509_NAME_get_index_by_NID(name, NID_organizationalUnitName, -1);
  if (i < 0) return "team";
  const ASN1_STRING* s = X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, i));
  return std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(s)),
                     static_cast<std::size_t>(ASN1_STRING_length(s)));
}

std::string sanitized_unit(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    out.push_back(ok ? c : '_');
  }
  return out.empty() ? std::string("team") : out.substr(0, 64);
}

struct Ca {
  Certificate cert;
  Key key;
};

Ca load_ca(const fs::path& dir) {
  const fs::path key_file = dir / dds::kCaKeyFile;
  if (!fs::exists(key_file)) {
    throw UsageError(key_file.string() +
                     ": missing: identities are issued where the CA key is kept");
  }
  Ca ca;
  ca.cert = certificate_from_pem(read_text(dir / dds::kCaFile), (dir / dds::kCaFile).string());
  ca.key = private_key_from_pem(read_text(key_file), key_file.string());
  return ca;
}

struct IdentityFiles {
  std::string key_pem;
  std::string cert_pem;
  std::string permissions_smime;
  std::string not_after;
};

// Key, certificate and permissions of one identity; the permissions' subject is read back
// from the certificate itself, so the two agree field by field (RFC 2253 order).
IdentityFiles make_identity(const Ca& ca, const std::string& identity, std::int64_t not_before_s,
                            std::int64_t not_after_s) {
  const auto role = role_of(identity);
  if (!role) {
    throw UsageError("unknown identity '" + identity +
                     "' (planner, agent_<i>, sim, mocap_bridge, px4_bridge_<i>, arm_bridge_<i>, "
                     "operator; i in 1.." +
                     std::to_string(scenario::kMaxTeamSize) + ")");
  }
  Key key = generate_key();
  CertificateSpec spec;
  spec.common_name = identity;
  spec.organization_unit = team_unit(ca.cert.get());
  spec.not_before_s = not_before_s;
  spec.not_after_s = not_after_s;
  Certificate cert = make_certificate(spec, key.get(), ca.cert.get(), ca.key.get());
  IdentityFiles f;
  f.key_pem = to_pem(key.get());
  f.cert_pem = to_pem(cert.get());
  f.not_after = not_after_text(cert.get());
  // Fast DDS reads grant times as local time; a day's margin at the start covers any
  // time zone, the end is the certificate's.
  const std::string grant_from =
      utc_text(std::time(nullptr) + std::min<std::int64_t>(not_before_s, 0) - kDay_s);
  const std::string subject = [&] {
    X509_NAME* n = X509_get_subject_name(cert.get());
    BIO* b = BIO_new(BIO_s_mem());
    X509_NAME_print_ex(b, n, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
    char* data = nullptr;
    const long len = BIO_get_mem_data(b, &data);
    std::string s(data, static_cast<std::size_t>(len > 0 ? len : 0));
    BIO_free(b);
    return s;
  }();
  f.permissions_smime = smime_sign(permissions_xml(identity, subject, grant_from, f.not_after,
                                                   grants_for(*role, instance_of(identity))),
                                   ca.cert.get(), ca.key.get());
  return f;
}

std::vector<Entry> identity_entries(const std::string& identity) {
  const std::string base = std::string(dds::kIdentitiesDir) + "/" + identity + "/";
  return {{"certificate", identity, base + dds::kCertificateFile},
          {"key", identity, base + dds::kPrivateKeyFile},
          {"permissions", identity, base + dds::kPermissionsFile}};
}

// `replace`: files exist and are replaced one by one; `with_permissions` false keeps the
// identity's permissions document (same subject, so it still applies).
void write_identity(const fs::path& dir, const std::string& identity, const IdentityFiles& f,
                    bool replace, bool with_permissions = true) {
  const fs::path id_dir = dir / dds::kIdentitiesDir / identity;
  make_dir(dir / dds::kIdentitiesDir);
  make_dir(id_dir);
  auto put = replace ? replace_file : write_new;
  put(id_dir / dds::kPrivateKeyFile, f.key_pem, kKeyMode);
  put(id_dir / dds::kCertificateFile, f.cert_pem, kPublicMode);
  if (with_permissions) put(id_dir / dds::kPermissionsFile, f.permissions_smime, kPublicMode);
}

bool empty_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && fs::directory_iterator(p, ec) == fs::directory_iterator();
}

// Moves the freshly made folder `staging` to `target`, replacing in an existing target only
// the files of its manifest.
void install(const fs::path& staging, const fs::path& target, const std::vector<Entry>& entries) {
  std::error_code ec;
  if (!fs::exists(target, ec)) {
    if (::rename(staging.c_str(), target.c_str()) != 0)
      io_fail(target, "cannot move the new folder into place");
    return;
  }
  if (empty_dir(target)) {
    if (::rmdir(target.c_str()) != 0 || ::rename(staging.c_str(), target.c_str()) != 0) {
      io_fail(target, "cannot move the new folder into place");
    }
    return;
  }
  // --force on a coflow security folder: what it listed goes, the rest of the folder stays.
  std::set<std::string> fresh;
  for (const Entry& e : entries) fresh.insert(e.path);
  for (const Entry& e : read_manifest(target)) {
    if (fresh.count(e.path) == 0) ::unlink((target / e.path).c_str());
  }
  make_dir(target);
  for (const Entry& e : entries) {
    const fs::path to = target / e.path;
    fs::path dir = target;
    for (const auto& part : fs::path(e.path).parent_path()) make_dir(dir /= part);
    if (::rename((staging / e.path).c_str(), to.c_str()) != 0)
      io_fail(to, "cannot move into place");
  }
  const fs::path manifest = target / dds::kManifestFile;
  if (::rename((staging / dds::kManifestFile).c_str(), manifest.c_str()) != 0)
    io_fail(manifest, "cannot move into place");
  // Folders of identities the new team no longer has, now empty.
  for (const auto& d : fs::directory_iterator(target / dds::kIdentitiesDir, ec)) {
    if (empty_dir(d.path())) ::rmdir(d.path().c_str());
  }
  fs::remove_all(staging, ec);
}

}  // namespace

std::vector<std::string> identities_from_team_file(const std::string& path) {
  try {
    // A scenario: the whole team of its team.agents (every process `coflow run` may start).
    const config::Node root = config::Node::load_file(path);
    if (root.has("team"))
      return team_identities(root.child("team").required_int("agents", 1, scenario::kMaxTeamSize));
    // A team inventory, read by `coflow launch`'s own reader: its processes, and the operator.
    const tools::Team team = tools::load_team(path);
    std::set<std::string> runs;
    int last_agent = 0;
    for (const tools::Computer& c : team.computers) {
      for (const config::RunProcess& p : c.processes) {
        runs.insert(p.name());
        if (p.role == config::RunProcess::Role::kAgent) last_agent = std::max(last_agent, p.id);
      }
    }
    runs.insert("operator");
    std::vector<std::string> ids;
    for (const std::string& id : team_identities(last_agent)) {
      if (runs.count(id) != 0) ids.push_back(id);
    }
    return ids;
  } catch (const config::ConfigError& e) {
    throw UsageError(e.what());
  }
}

InitResult init(const InitOptions& o) {
  if (o.team_file.empty() && (o.agents < 1 || o.agents > scenario::kMaxTeamSize))
    throw UsageError("--agents must be in 1.." + std::to_string(scenario::kMaxTeamSize) +
                     " (the largest team), not " + std::to_string(o.agents));
  const std::vector<std::string> identities =
      o.team_file.empty() ? team_identities(o.agents) : identities_from_team_file(o.team_file);
  if (o.days < 1 || o.days > 36500)
    throw UsageError("--days must be in 1..36500, not " + std::to_string(o.days));
  if (o.dir.empty()) throw UsageError("no folder given");
  fs::path target = fs::absolute(fs::path(o.dir)).lexically_normal();
  if (!target.has_filename()) target = target.parent_path();  // "keys/" or "."
  if (target == target.root_path())
    throw UsageError("refusing to make a security folder of " + target.string());
  std::error_code ec;
  if (fs::exists(target, ec) && !empty_dir(target)) {
    if (!fs::is_directory(target, ec))
      throw UsageError(target.string() + ": exists and is not a folder");
    if (!o.force) {
      throw UsageError(target.string() +
                       ": exists; coflow security init replaces it only with --force");
    }
    read_manifest(target);  // throws UsageError when it is not ours
  }

  fs::path parent = target.parent_path();
  std::string tmpl = (parent / ("." + target.filename().string() + ".new-XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr)
    io_fail(parent, "cannot create a folder next to " + target.string());
  const fs::path staging(tmpl);
  try {
    make_dir(staging);
    const std::int64_t valid_s = static_cast<std::int64_t>(o.days) * kDay_s;
    const std::string unit = sanitized_unit(
        o.team_file.empty() ? std::string("team") : fs::path(o.team_file).stem().string());
    Ca ca;
    ca.key = generate_key();
    CertificateSpec ca_spec{"coflow_ca", unit, -kBackdate_s, valid_s, true};
    ca.cert = make_certificate(ca_spec, ca.key.get(), nullptr, nullptr);
    write_new(staging / dds::kCaKeyFile, to_pem(ca.key.get()), kKeyMode);
    write_new(staging / dds::kCaFile, to_pem(ca.cert.get()), kPublicMode);
    write_new(staging / dds::kGovernanceFile,
              smime_sign(governance_xml(), ca.cert.get(), ca.key.get()), kPublicMode);
    std::vector<Entry> entries = {{"ca", "-", dds::kCaFile},
                                  {"ca-key", "-", dds::kCaKeyFile},
                                  {"governance", "-", dds::kGovernanceFile}};
    InitResult result;
    result.identities = identities;
    for (const std::string& id : result.identities) {
      const IdentityFiles f = make_identity(ca, id, -kBackdate_s, valid_s);
      write_identity(staging, id, f, false);
      result.not_after = f.not_after;
      for (const Entry& e : identity_entries(id)) entries.push_back(e);
    }
    write_new(staging / dds::kManifestFile, manifest_text(entries), kPublicMode);
    install(staging, target, entries);
    return result;
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
}

std::string issue(const std::string& dir, const std::string& identity, int days) {
  if (days < 1 || days > 36500)
    throw UsageError("--days must be in 1..36500, not " + std::to_string(days));
  const fs::path d = fs::absolute(fs::path(dir)).lexically_normal();
  std::vector<Entry> entries = read_manifest(d);
  const Ca ca = load_ca(d);
  // Never past the CA: a certificate outliving its issuer would be refused anyway.
  std::int64_t valid_s = static_cast<std::int64_t>(days) * kDay_s;
  const int ca_days_left = [&] {
    int day = 0;
    int sec = 0;
    ASN1_TIME_diff(&day, &sec, nullptr, X509_get0_notAfter(ca.cert.get()));
    return day;
  }();
  valid_s = std::min<std::int64_t>(valid_s, static_cast<std::int64_t>(ca_days_left) * kDay_s);
  if (valid_s <= 0)
    throw UsageError((d / dds::kCaFile).string() +
                     ": expires within a day: run coflow security init anew");
  const IdentityFiles f = make_identity(ca, identity, -kBackdate_s, valid_s);
  write_identity(d, identity, f, true);
  bool listed = false;
  for (const Entry& e : entries) listed = listed || e.identity == identity;
  if (!listed) {
    for (const Entry& e : identity_entries(identity)) entries.push_back(e);
    replace_file(d / dds::kManifestFile, manifest_text(entries), kPublicMode);
  }
  return f.not_after;
}

std::string revoke(const std::string& dir, const std::string& identity) {
  const fs::path d = fs::absolute(fs::path(dir)).lexically_normal();
  std::vector<Entry> entries = read_manifest(d);
  if (!role_of(identity)) throw UsageError("unknown identity '" + identity + "'");
  const fs::path cert_file = d / dds::kIdentitiesDir / identity / dds::kCertificateFile;
  if (!fs::exists(cert_file)) throw UsageError(cert_file.string() + ": missing: nothing to revoke");
  const Ca ca = load_ca(d);
  const Certificate cert = certificate_from_pem(read_text(cert_file), cert_file.string());
  std::string serial = serial_hex(cert.get());
  const fs::path crl_file = d / dds::kCrlFile;
  std::vector<std::string> serials;
  if (fs::exists(crl_file)) serials = crl_serials(read_text(crl_file), crl_file.string());
  bool listed = false;
  for (const auto& s : serials) listed = listed || s == serial;
  if (!listed) serials.push_back(serial);
  replace_file(crl_file, make_crl(ca.cert.get(), ca.key.get(), serials), kPublicMode);
  bool has_crl = false;
  for (const Entry& e : entries) has_crl = has_crl || e.kind == "crl";
  if (!has_crl) {
    entries.push_back({"crl", "-", dds::kCrlFile});
    replace_file(d / dds::kManifestFile, manifest_text(entries), kPublicMode);
  }
  return serial;
}

void issue_certificate_window(const std::string& dir, const std::string& identity,
                              std::int64_t not_before_s, std::int64_t not_after_s) {
  const fs::path d = fs::absolute(fs::path(dir)).lexically_normal();
  const Ca ca = load_ca(d);
  const IdentityFiles f = make_identity(ca, identity, not_before_s, not_after_s);
  write_identity(d, identity, f, true, false);
}

}  // namespace coflow::security

#pragma once
// A security folder: what `coflow security init` writes, and the two operations on one
// identity afterwards (re-issue, revoke). The layout is coflow::dds::security_files();
// docs/security.md says which files go to which computer.
//
//   DIR/manifest                       what is here (coflow replaces only these files)
//   DIR/ca.pem, DIR/ca_key.pem         the CA (its key stays with the operator)
//   DIR/governance.p7s                 signed governance
//   DIR/crl.pem                        revoked identities (after `coflow security revoke`)
//   DIR/identities/<id>/cert.pem, key.pem, permissions.p7s

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace coflow::security {

// Bad input (exit 2): an existing folder, an unknown identity, a bad team file.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct InitOptions {
  std::string dir;        // the security folder to make
  int agents{0};          // team size (--agents N), 1..64
  std::string team_file;  // or the identities of this file (--team FILE)
  bool force{false};      // replace an existing coflow security folder
  int days{365};          // validity of the CA and every certificate, 1..36500
};

struct InitResult {
  std::vector<std::string> identities;  // in team_identities() order
  std::string not_after;                // certificates valid until (UTC)
};

// The identities of a team file, in team_identities() order: for a team inventory
// (deploy/teams/*.yaml, read by the reader `coflow launch` uses) the processes its computers
// run and the operator; for a scenario every identity of its team.agents. A bridge that a
// team inventory does not list gets its identity later with issue(). Throws UsageError
// with the reader's one line ("<file>: <key>: <problem>").
std::vector<std::string> identities_from_team_file(const std::string& path);

// Makes the folder. An existing folder is refused (UsageError) unless it is empty, or
// `force` is set and it is a coflow security folder (has a manifest); then only the files
// its manifest lists are replaced. Keys are written 0600, folders 0700, all files made
// in a fresh folder first, so that a failure leaves an existing one untouched.
InitResult init(const InitOptions& options);

// A new key, certificate and permissions for `identity` from the folder's CA (rotation
// of one identity, or one more bridge), valid `days`.
// Returns the new certificate's validity end (UTC).
std::string issue(const std::string& dir, const std::string& identity, int days);
// Lists the identity's current certificate in DIR/crl.pem (kept with earlier entries).
// Every process that has the new crl.pem refuses that certificate at its next handshake.
// Returns the revoked serial number (hex).
std::string revoke(const std::string& dir, const std::string& identity);

// For tests of refusals: a new key and certificate for `identity` from the folder's CA,
// valid from now + not_before_s to now + not_after_s (both may be in the past), written
// in place; its permissions document is kept (same subject, so it still applies).
void issue_certificate_window(const std::string& dir, const std::string& identity,
                              std::int64_t not_before_s, std::int64_t not_after_s);

}  // namespace coflow::security

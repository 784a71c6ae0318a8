#pragma once
// The computer's side of `coflow launch`: what the launcher runs over ssh on each onboard
// computer (`coflow remote ...`, not meant for people). A session's stdin is the
// launcher's lifeline: when it closes (the launcher stopped, died, or the ssh session was
// lost) whatever the session started is stopped.
#include <string>
#include <vector>

namespace coflow::tools {

struct RemoteArgs {
  // exec: runs `command` (a coflow process), its output to `log` and to our stdout, and
  // stops it (SIGTERM, then SIGKILL after grace_s) when stdin closes or a stop signal comes.
  std::vector<std::string> command;
  std::string log;
  double grace_s{3.0};
  bool detach{
      false};  // no lifeline: the process keeps running after the session (coflow launch --detach)
  // "on-failure": a process that dies (not exit 0, not exit 2: a refusal) is started again at
  // once with --life k, at most max_restarts times (the team file's `restart:`).
  std::string restart{"no"};
  int max_restarts{5};
  // versions: `--version` of each of `binaries` (full paths), one line each.
  std::vector<std::string> binaries;
  // probe: a DDS participant with the computer's profile that says when it has discovered
  // `expect` others, then stays until stdin closes (or timeout_s).
  std::string profile_file, profile;
  int domain_id{0};
  std::string partition;
  int expect{0};
  double timeout_s{10.0};
};

int remote_exec(const RemoteArgs& a);
int remote_versions(const RemoteArgs& a);
int remote_probe(const RemoteArgs& a);
int remote_clock();  // answers each line on stdin with CLOCK_REALTIME in ns

// Prefix of the lines that remote_exec writes itself (not the process's).
inline constexpr const char* kRemoteTag = "coflow-remote: ";

}  // namespace coflow::tools

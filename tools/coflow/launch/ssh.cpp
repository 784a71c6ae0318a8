#include "ssh.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace coflow::tools {

namespace fs = std::filesystem;

std::string shq(const std::string& s) {
  const bool plain =
      !s.empty() &&
      s.find_first_not_of(
          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./:=@%+,-") ==
          std::string::npos;
  if (plain) return s;
  std::string out = "'";
  for (const char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string shell_line(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + shq(a);
  return s;
}

std::string which(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    const fs::path p = fs::path(d.empty() ? "." : d) / name;
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "/usr/bin/" + name;
}

std::vector<std::string> Ssh::common(bool scp) const {
  std::vector<std::string> v;
  if (!t_.ssh_config.empty()) v.insert(v.end(), {"-F", t_.ssh_config});
  v.insert(v.end(),
           {"-o", "BatchMode=yes", "-o",
            "ConnectTimeout=" +
                std::to_string(std::max(1, static_cast<int>(std::lround(t_.connect_timeout_s)))),
            // A link that stops answering is found in ~6 s (the remote side has its
            // sshd's ClientAlive settings: docs/deployment.md).
            "-o", "ServerAliveInterval=2", "-o", "ServerAliveCountMax=3"});
  for (const std::string& o : t_.ssh_options) v.insert(v.end(), {"-o", o});
  if (c_.ssh.port != 0) v.insert(v.end(), {scp ? "-P" : "-p", std::to_string(c_.ssh.port)});
  if (!c_.ssh.key.empty()) v.insert(v.end(), {"-i", c_.ssh.key, "-o", "IdentitiesOnly=yes"});
  return v;
}

std::string Ssh::destination() const {
  if (!c_.ssh.alias.empty()) return c_.ssh.alias;
  return c_.ssh.user.empty() ? c_.ssh.host : c_.ssh.user + "@" + c_.ssh.host;
}

std::vector<std::string> Ssh::command(const std::vector<std::string>& remote_argv) const {
  return shell(shell_line(remote_argv));
}

std::vector<std::string> Ssh::shell(const std::string& line) const {
  std::vector<std::string> v = {"-T"};
  const auto c = common(false);
  v.insert(v.end(), c.begin(), c.end());
  v.insert(v.end(), {destination(), "--", line});
  return v;
}

std::vector<std::string> Ssh::scp(const std::vector<std::string>& from,
                                  const std::string& to) const {
  std::vector<std::string> v = {"-q", "-B", "-r"};
  const auto c = common(true);
  v.insert(v.end(), c.begin(), c.end());
  v.insert(v.end(), from.begin(), from.end());
  v.push_back(to);
  return v;
}

std::string Ssh::described() const {
  if (!c_.ssh.alias.empty()) return "ssh alias " + c_.ssh.alias;
  return destination() + (c_.ssh.port != 0 ? ":" + std::to_string(c_.ssh.port) : "");
}

}  // namespace coflow::tools

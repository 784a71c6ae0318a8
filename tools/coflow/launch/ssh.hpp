#pragma once
// The OpenSSH command lines of `coflow launch`: one computer's ssh and scp arguments from
// the team file (batch mode, its port, key or alias, the team's options), and the quoting
// of a command line for the remote user's shell.
#include <string>
#include <vector>

#include "team.hpp"

namespace coflow::tools {

// One word for the remote user's shell (ssh hands the command line to it).
std::string shq(const std::string& s);
// The words quoted and joined with spaces.
std::string shell_line(const std::vector<std::string>& argv);
// The program's path on PATH (/usr/bin/<name> when none is found).
std::string which(const std::string& name);

class Ssh {
 public:
  Ssh(const Team& t, const Computer& c) : t_(t), c_(c) {}

  std::vector<std::string> common(bool scp) const;
  std::string destination() const;
  // ssh ... <destination> -- <command line>; -T: no terminal (the lifeline is stdin).
  std::vector<std::string> command(const std::vector<std::string>& remote_argv) const;
  // The same with a command line for the remote shell as it is (only plain words in it).
  std::vector<std::string> shell(const std::string& line) const;
  std::vector<std::string> scp(const std::vector<std::string>& from, const std::string& to) const;
  std::string remote(const std::string& path) const { return destination() + ":" + path; }
  std::string described() const;

 private:
  const Team& t_;
  const Computer& c_;
};

}  // namespace coflow::tools

#include "coflow/security/command.hpp"

#include <iostream>

#include "coflow/scenario/scenario.hpp"
#include "coflow/security/pki.hpp"

namespace coflow::security {

CLI::App* add_security_command(CLI::App& app, SecurityArgs& a) {
  auto* sec =
      app.add_subcommand("security", "DDS Security: keys, certificates and permissions of a team");
  sec->require_subcommand(1);

  a.init_cmd = sec->add_subcommand(
      "init", "make a CA, one identity per process, governance and permissions");
  a.init_cmd->add_option("dir", a.init.dir, "folder to make (refused if it exists, unless --force)")
      ->required();
  auto* agents = a.init_cmd->add_option("--agents", a.init.agents, "number of agents in the team")
                     ->check(CLI::Range(1, scenario::kMaxTeamSize));
  auto* team = a.init_cmd->add_option(
      "--team", a.init.team_file,
      "a team file (coflow launch's): its processes; or a scenario: its team.agents");
  agents->excludes(team);
  a.init_cmd->add_flag("--force", a.init.force, "replace an existing coflow security folder");
  a.init_cmd->add_option("--days", a.init.days, "validity of the CA and every certificate, days")
      ->check(CLI::Range(1, 36500));

  a.issue_cmd =
      sec->add_subcommand("issue", "a new key, certificate and permissions for one identity");
  a.issue_cmd->add_option("dir", a.dir, "security folder (with its ca_key.pem)")->required();
  a.issue_cmd->add_option("--identity", a.identity, "e.g. agent_2, px4_bridge_3, operator")
      ->required();
  a.issue_cmd->add_option("--days", a.days, "validity, days (at most the CA's)")
      ->check(CLI::Range(1, 36500));

  a.revoke_cmd = sec->add_subcommand("revoke", "list one identity's certificate in crl.pem");
  a.revoke_cmd->add_option("dir", a.dir, "security folder (with its ca_key.pem)")->required();
  a.revoke_cmd->add_option("--identity", a.identity, "identity whose certificate is revoked")
      ->required();
  return sec;
}

int run_security_command(const SecurityArgs& a) {
  try {
    if (a.init_cmd != nullptr && *a.init_cmd) {
      if (a.init.team_file.empty() && a.init.agents == 0)
        throw UsageError("give --agents N or --team FILE");
      const InitResult r = init(a.init);
      std::cout << "coflow security init: " << a.init.dir << ": a CA and " << r.identities.size()
                << " identities (";
      for (std::size_t i = 0; i < r.identities.size(); ++i)
        std::cout << (i > 0 ? ", " : "") << r.identities[i];
      std::cout << ") valid until " << r.not_after << " UTC; ca_key.pem stays off the aircraft\n";
      return 0;
    }
    if (a.issue_cmd != nullptr && *a.issue_cmd) {
      const std::string until = issue(a.dir, a.identity, a.days);
      std::cout << "coflow security issue: " << a.dir << ": " << a.identity
                << " re-issued, valid until " << until << " UTC; copy identities/" << a.identity
                << "/ to its computer\n";
      return 0;
    }
    if (a.revoke_cmd != nullptr && *a.revoke_cmd) {
      const std::string serial = revoke(a.dir, a.identity);
      std::cout << "coflow security revoke: " << a.dir << ": " << a.identity << " (serial "
                << serial
                << ") revoked; copy crl.pem to every computer and restart its processes\n";
      return 0;
    }
  } catch (const UsageError& e) {
    std::cerr << "coflow security: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "coflow security: " << e.what() << '\n';
    return 1;
  }
  return 2;
}

}  // namespace coflow::security

#include "launch/plan.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "flight/processes.hpp"
#include "sha256.hpp"

namespace coflow::tools {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

namespace {

Shipped ship(const std::string& local, const std::string& content, const Computer& c,
             const std::string& name) {
  const std::string key = sha256_hex(content) + "/" + name;
  return {local, c.work + "/files/" + key, key};
}

std::string file_safe(const std::string& s) {
  std::string out;
  for (const char ch : s)
    out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.')
               ? ch
               : '_';
  return out;
}

// `coflow remote exec ... -- <process> <every process's arguments> <its own>`.
std::vector<std::string> remote_command(const LaunchArgs& a, const Team& team,
                                        const ComputerPlan& p, const config::RunProcess& rp,
                                        const check::CheckedScenario& checked,
                                        const std::string& partition) {
  const Computer& c = *p.c;
  std::vector<std::string> cmd = {c.bin("coflow"),
                                  "remote",
                                  "exec",
                                  "--log",
                                  p.run_dir + "/logs/" + rp.name() + ".log",
                                  "--grace",
                                  seconds_text(a.grace_s)};
  if (a.detach) cmd.push_back("--detach");
  if (c.restart_on_failure && may_restart(rp, checked.layout))
    cmd.insert(cmd.end(), {"--restart", "on-failure"});
  cmd.insert(cmd.end(),
             {"--", c.bin(rp.binary()), "--scenario", p.scenario.remote, "--out", p.run_dir,
              "--clock", a.clock, "--domain", std::to_string(team.domain_id), "--partition",
              partition, "--profile-file", p.profile.remote, "--profile", c.profile_name});
  const std::vector<std::string> own = own_arguments(rp, checked);
  cmd.insert(cmd.end(), own.begin(), own.end());
  if (rp.ends_run() && !c.flight_controller_address.empty())
    cmd.insert(cmd.end(), {"--flight-controller-address", c.flight_controller_address});
  // Each process finds its own identity in the folder by its name (agent_2, planner, ...).
  if (!a.security_dir.empty()) cmd.insert(cmd.end(), {"--security", a.security_dir});
  return cmd;
}

}  // namespace

std::vector<ComputerPlan> plan_launch(const LaunchArgs& a, const Team& team,
                                      const check::CheckedScenario& checked,
                                      const LaunchNames& names) {
  const std::string scenario_text = slurp(a.scenario);
  const std::string scenario_name = file_safe(fs::path(a.scenario).filename().string());
  std::vector<ComputerPlan> plans;
  for (const Computer& c : team.computers) {
    ComputerPlan p;
    p.c = &c;
    p.ssh = std::make_unique<Ssh>(team, c);
    p.scenario = ship(fs::absolute(a.scenario).string(), scenario_text, c, scenario_name);
    p.profile_text = render_profile(slurp(c.profile_file), team, c);
    p.profile = ship("", p.profile_text, c, c.name + ".xml");
    p.run_dir = c.work + "/runs/" + names.id;
    for (const config::RunProcess& rp : c.processes)
      p.commands.emplace_back(rp, remote_command(a, team, p, rp, checked, names.partition));
    plans.push_back(std::move(p));
  }
  return plans;
}

void print_plan(std::ostream& os, const LaunchArgs& a, const Team& team,
                const check::CheckedScenario& checked, const std::vector<ComputerPlan>& plans) {
  const std::string ssh_path = which("ssh");
  os << "team " << team.name << " (" << team.file << "), scenario " << checked.scenario.name
     << ", clock " << a.clock << ", domain " << team.domain_id << "\n";
  for (const ComputerPlan& p : plans) {
    os << p.c->name << " (" << p.ssh->described() << ", install " << p.c->install << ", address "
       << p.c->address << ")\n";
    os << "  copy " << p.scenario.local << " -> " << p.scenario.remote << "\n";
    os << "  copy " << p.c->profile_file << " (rendered) -> " << p.profile.remote << "\n";
    std::vector<std::string> ssh_argv = p.ssh->command({});
    ssh_argv.resize(ssh_argv.size() - 1);  // without the (empty) command line
    os << "  over: " << ssh_path << " " << shell_line(ssh_argv) << " <command>\n";
    for (const auto& [rp, cmd] : p.commands)
      os << "  " << rp.label() << ": " << shell_line(cmd) << "\n";
  }
}

}  // namespace coflow::tools

#include "team.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace coflow::tools {

namespace fs = std::filesystem;

namespace {

// Paths and names travel through the remote user's shell and through SFTP: only
// characters that mean nothing to either are accepted, so nothing needs quoting twice.
bool plain(const std::string& s, const std::string& extra) {
  if (s.empty()) return false;
  for (const char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') ||
                    (ch >= '0' && ch <= '9') || ch == '_' || ch == '-' ||
                    extra.find(ch) != std::string::npos;
    if (!ok) return false;
  }
  return true;
}

std::string plain_string(const config::Node& n, const std::string& key, const std::string& extra,
                         const std::string& fallback, bool required) {
  std::string v = required ? n.required_string(key) : n.optional_string(key, fallback);
  // ssh, scp and mkdir would take it for an option ("-oProxyCommand=...").
  if (!v.empty() && v.front() == '-') n.fail(key, "'" + v + "' must not start with '-'");
  if ((required || n.has(key)) && !plain(v, extra))
    n.fail(key, "'" + v + "' may hold only letters, digits and " +
                    (extra.empty() ? "_-" : "_-" + extra));
  return v;
}

// A path from the team file: ~/ is the user's home, a relative one is the team file's folder.
std::string resolve_path(const std::string& p, const fs::path& base) {
  if (p.rfind("~/", 0) == 0) {
    const char* home = std::getenv("HOME");
    return (fs::path(home != nullptr ? home : "/") / p.substr(2)).string();
  }
  return fs::path(p).is_relative() ? (base / p).lexically_normal().string() : p;
}

// "agent 2" and the like: a per-aircraft process and its id 1..999.
bool parse_numbered(const config::Node& n, const std::string& key, const std::string& s,
                    const std::string& word, int& id) {
  if (s.rfind(word + " ", 0) != 0) return false;
  const std::string digits = s.substr(word.size() + 1);
  if (digits.empty() || digits.size() > 3 ||
      digits.find_first_not_of("0123456789") != std::string::npos || digits == "0")
    n.fail(key, "'" + s + "': " + (word == "agent" ? "an " : "a ") + word + " is '" + word +
                    " <id>' with id 1..999");
  id = std::stoi(digits);
  return true;
}

config::RunProcess parse_process(const config::Node& n, const std::string& key,
                                 const std::string& s) {
  using Role = config::RunProcess::Role;
  if (s == "sim") return {Role::kSim, 0};
  if (s == "planner") return {Role::kPlanner, 0};
  if (s == "planner standby") return {Role::kPlanner, 1};
  if (s == "mocap_bridge") return {Role::kMocapBridge, 0};
  int id = 0;
  if (parse_numbered(n, key, s, "agent", id)) return {Role::kAgent, id};
  if (parse_numbered(n, key, s, "px4_bridge", id)) return {Role::kPx4Bridge, id};
  if (parse_numbered(n, key, s, "arm_bridge", id)) return {Role::kArmBridge, id};
  n.fail(key, "'" + s +
                  "' is not sim, planner, 'planner standby', mocap_bridge, 'agent <id>', "
                  "'px4_bridge <id>' or "
                  "'arm_bridge <id>'");
  return {};
}

Computer load_computer(const config::Node& n, const fs::path& base) {
  n.reject_unknown({"name", "ssh", "install", "work", "address", "flight_controller_address",
                    "profile", "processes", "restart"});
  Computer c;
  c.name = plain_string(n, "name", "", "", true);
  const config::Node ssh = n.child("ssh");
  ssh.reject_unknown({"alias", "host", "user", "port", "key"});
  c.ssh.alias = plain_string(ssh, "alias", ".", "", false);
  c.ssh.host = plain_string(ssh, "host", ".:", "", false);
  if (c.ssh.alias.empty() == c.ssh.host.empty())
    ssh.fail(c.ssh.alias.empty() ? "host" : "alias", "give either alias or host");
  if (!c.ssh.alias.empty() && (ssh.has("user") || ssh.has("port") || ssh.has("key")))
    ssh.fail("alias", "an alias takes user, port and key from the ssh config; give them there");
  c.ssh.user = plain_string(ssh, "user", ".", "", false);
  c.ssh.port = ssh.optional_int("port", 0, 1, 65535);
  if (ssh.has("key")) {
    c.ssh.key = resolve_path(ssh.required_string("key"), base);
  }
  c.install = plain_string(n, "install", "/.", "/usr/local", false);
  c.work = plain_string(n, "work", "/.", "/var/tmp/coflow", false);
  c.address =
      plain_string(n, "address", ".:", c.ssh.host.empty() ? "127.0.0.1" : c.ssh.host, false);
  const config::Node prof = n.child("profile");
  prof.reject_unknown({"file", "name"});
  c.profile_file = resolve_path(prof.required_string("file"), base);
  if (!fs::is_regular_file(c.profile_file)) prof.fail("file", c.profile_file + ": no such file");
  c.profile_name = plain_string(prof, "name", ".", "", true);
  const std::vector<std::string> procs = n.optional_strings("processes", {});
  if (procs.empty()) n.fail("processes", "is required: what this computer runs");
  for (std::size_t i = 0; i < procs.size(); ++i)
    c.processes.push_back(parse_process(n, "processes[" + std::to_string(i) + "]", procs[i]));
  if (n.has("restart")) {
    const std::string r = n.required_string("restart");
    if (r != "on-failure" && r != "no") n.fail("restart", "'" + r + "' is not on-failure or no");
    c.restart_on_failure = r == "on-failure";
  }
  c.flight_controller_address = plain_string(n, "flight_controller_address", ".:", "", false);
  if (!c.flight_controller_address.empty()) {
    const bool sim = std::any_of(
        c.processes.begin(), c.processes.end(),
        [](const config::RunProcess& p) { return p.role == config::RunProcess::Role::kSim; });
    if (!sim) n.fail("flight_controller_address", "is the simulator's: this computer runs none");
    if (c.flight_controller_address == c.address)
      n.fail("flight_controller_address", "must differ from address");
  }
  return c;
}

}  // namespace

Team load_team(const std::string& path) {
  const config::Node root = config::Node::load_file(path);
  root.reject_unknown({"name", "domain", "ssh_config", "ssh_options", "connect_timeout_s",
                       "probe_timeout_s", "max_clock_offset_ms", "computers"});
  const fs::path base = fs::absolute(path).parent_path();
  Team t;
  t.file = path;
  t.name = plain_string(root, "name", ".", "", true);
  t.domain_id = root.optional_int("domain", 0, 0, 232);
  if (root.has("ssh_config")) {
    t.ssh_config = resolve_path(root.required_string("ssh_config"), base);
    if (!fs::is_regular_file(t.ssh_config))
      root.fail("ssh_config", t.ssh_config + ": no such file");
  }
  t.ssh_options = root.optional_strings("ssh_options", {});
  for (std::size_t i = 0; i < t.ssh_options.size(); ++i) {
    const std::string& o = t.ssh_options[i];
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0 || o.find_first_of(" \t\n") != std::string::npos)
      root.fail("ssh_options[" + std::to_string(i) + "]", "'" + o + "' is not Option=value");
  }
  t.connect_timeout_s = root.optional_double("connect_timeout_s", t.connect_timeout_s, 0.5, 120.0);
  t.probe_timeout_s = root.optional_double("probe_timeout_s", t.probe_timeout_s, 0.5, 300.0);
  t.max_clock_offset_ms =
      root.optional_double("max_clock_offset_ms", t.max_clock_offset_ms, 0.0, 1e6);
  const std::vector<config::Node> list = root.list("computers", true);
  if (list.empty()) root.fail("computers", "needs at least one computer");
  std::set<std::string> names;
  std::set<std::string> seen_processes;
  for (std::size_t i = 0; i < list.size(); ++i) {
    Computer c = load_computer(list[i], base);
    if (!names.insert(c.name).second) list[i].fail("name", "'" + c.name + "' is given twice");
    for (std::size_t k = 0; k < c.processes.size(); ++k) {
      if (!seen_processes.insert(c.processes[k].label()).second)
        list[i].fail("processes[" + std::to_string(k) + "]",
                     "'" + c.processes[k].label() + "' runs on two computers");
    }
    t.computers.push_back(std::move(c));
  }
  return t;
}

namespace {

// Why the scenario has no such process, for people.
std::string not_in_layout(const config::RunProcess& p, const config::RunLayout& layout) {
  using Role = config::RunProcess::Role;
  switch (p.role) {
    case Role::kMocapBridge:
      return "the scenario has no mocap source";
    case Role::kPx4Bridge:
      return layout.through_px4() ? "the scenario has " + std::to_string(layout.agents) + " agents"
                                  : "the scenario has no px4 section";
    case Role::kArmBridge:
      return layout.arm_bridges ? "the scenario has " + std::to_string(layout.agents) + " agents"
                                : "the scenario has no arm_servos section";
    case Role::kPlanner:
      return "the scenario asks for no standby (run.standby_planner)";
    default:
      return "the scenario has " + std::to_string(layout.agents) + " agents";
  }
}

}  // namespace

std::string check_team_against(const Team& team, const config::RunLayout& layout) {
  const auto& need = layout.processes;
  for (const Computer& c : team.computers) {
    for (const config::RunProcess& p : c.processes) {
      if (std::find(need.begin(), need.end(), p) == need.end())
        return team.file + ": computers: " + c.name + ": '" + p.label() + "' but " +
               not_in_layout(p, layout);
    }
  }
  for (const config::RunProcess& p : need) {
    // Lockstep: the simulator owns time. On the wall clock without it, hardware stands in.
    if (p.role == config::RunProcess::Role::kSim && !layout.lockstep()) continue;
    const bool somewhere =
        std::any_of(team.computers.begin(), team.computers.end(), [&p](const Computer& c) {
          return std::find(c.processes.begin(), c.processes.end(), p) != c.processes.end();
        });
    if (!somewhere)
      return team.file + ": computers: no computer runs '" + p.label() + "'" +
             (p.ends_run() ? " (lockstep needs the simulator)" : "");
  }
  return {};
}

std::string render_profile(const std::string& text, const Team& team, const Computer& c) {
  std::string peers;
  std::set<std::string> seen;
  for (const Computer& o : team.computers) {
    if (!seen.insert(o.address).second) continue;
    peers += "<locator><udpv4><address>" + o.address + "</address></udpv4></locator>";
  }
  auto replace_all = [](std::string s, const std::string& from, const std::string& to) {
    for (auto pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size()))
      s.replace(pos, from.size(), to);
    return s;
  };
  // Discovery is sent to participant ids 0 .. range-1 at each address: as many as the
  // busiest address runs, and one more (a tool, or a process restarted while its old
  // participant is still there). The default of 32 made discovery most of what an agent's
  // computer received (docs/deployment.md, "Wi-Fi").
  std::map<std::string, int> per_address;
  int range = 1;
  for (const Computer& o : team.computers)
    range = std::max(range, per_address[o.address] += static_cast<int>(o.processes.size()));
  return replace_all(replace_all(replace_all(text, "COFLOW_PEER_RANGE", std::to_string(range + 1)),
                                 "COFLOW_PEERS", peers),
                     "COFLOW_ADDRESS", c.address);
}

}  // namespace coflow::tools

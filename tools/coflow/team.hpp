#pragma once
// A team inventory (deploy/teams/*.yaml): the onboard computers of one team, how to reach
// each over OpenSSH, where coflow is installed there, its DDS profile and which coflow
// processes it runs. Read with the scenario's strict reader: every problem is one line
// "<file>: <key>: <problem>" (config::ConfigError, exit 2). `coflow launch` reads it,
// and `coflow security init --team` (its identities: one per process; library coflow::team).
#include <string>
#include <vector>

#include "coflow/config/run_layout.hpp"
#include "coflow/config/yaml_node.hpp"

namespace coflow::tools {

// How to reach a computer: an alias of the user's ssh config, or host/user/port/key.
struct SshTarget {
  std::string alias;
  std::string host;
  std::string user;
  int port{0};      // 0: ssh's own default (22, or the config's)
  std::string key;  // identity file on the launching computer; "" = ssh's default
};

struct Computer {
  std::string name;  // [A-Za-z0-9_-]
  SshTarget ssh;
  std::string install;  // prefix: <install>/bin/coflow, <install>/bin/coflow_agent...
  std::string work;     // its folder for copied files and runs
  std::string address;  // its DDS address (COFLOW_ADDRESS in a profile template)
  // The simulator's flight-controller side (its onboard states, the agents' commands; local
  // on a real aircraft) on an address of its own, so that a link emulator or a firewall can
  // tell that traffic from what crosses the air; "" = on `address` like the rest.
  std::string flight_controller_address;
  // `restart: on-failure`: its agents and bridges (a planner beside its standby) are started
  // again on this computer at once when they die (wall clock; coflow remote exec --restart).
  bool restart_on_failure{false};
  std::string profile_file;  // on the launching computer, resolved against the team file
  std::string profile_name;
  // What it runs, in the team file's words: sim, planner, mocap_bridge, "agent <i>",
  // "px4_bridge <i>", "arm_bridge <i>" (config::RunProcess::label()).
  std::vector<config::RunProcess> processes;
  std::string bin(const std::string& binary) const { return install + "/bin/" + binary; }
};

struct Team {
  std::string file;
  std::string name;
  int domain_id{0};
  std::string ssh_config;                // -F for every ssh and scp ("" = the user's own)
  std::vector<std::string> ssh_options;  // -o for every ssh and scp
  double connect_timeout_s{5.0};
  double probe_timeout_s{10.0};
  double max_clock_offset_ms{5.0};  // a larger offset is warned about
  std::vector<Computer> computers;
};

// Reads and validates the file on its own (the scenario is checked against it later).
Team load_team(const std::string& path);

// "" when every process of the flight's layout is on a computer and every computer's
// processes are the layout's, else one line naming the team file and the process. (A process
// on two computers is refused by load_team.) On the wall clock the simulator may be on
// none: the hardware stands in for it.
std::string check_team_against(const Team& team, const config::RunLayout& layout);

// A profile file as it goes to `c`: COFLOW_ADDRESS becomes the computer's address,
// COFLOW_PEERS the initial-peer locators of every computer of the team and
// COFLOW_PEER_RANGE how many participants an address may have.
std::string render_profile(const std::string& text, const Team& team, const Computer& c);

}  // namespace coflow::tools

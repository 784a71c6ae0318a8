#pragma once
// A team inventory (deploy/teams/*.yaml): the onboard computers of one team, how to reach
// each over OpenSSH, where coflow is installed there, its DDS profile and which coflow
// processes it runs. Read with the scenario's strict reader: every problem is one line
// "<file>: <key>: <problem>" (config::ConfigError, exit 2). `coflow launch` reads it,
// and `coflow security init --team` (its identities: one per process; library coflow::team).
#include <string>
#include <vector>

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

// One coflow process on a computer.
struct TeamProcess {
  enum class Kind { kSim, kPlanner, kAgent, kMocapBridge };
  Kind kind{Kind::kAgent};
  int id{0};                   // agents: 1..N
  std::string label() const;   // "sim", "planner", "agent 2", "mocap_bridge"
  std::string name() const;    // file-safe: "sim", "planner", "agent_2", "mocap_bridge"
  std::string binary() const;  // "coflow_sim", "coflow_agent", ...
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
  std::string profile_file;  // on the launching computer, resolved against the team file
  std::string profile_name;
  std::vector<TeamProcess> processes;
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

// "" when every process the scenario needs is on exactly one computer, else one line
// naming the team file's key and the problem.
std::string check_team_against(const Team& team, int agents, bool uses_bridge,
                               const std::string& clock);

// A profile file as it goes to `c`: COFLOW_ADDRESS becomes the computer's address,
// COFLOW_PEERS the initial-peer locators of every computer of the team and
// COFLOW_PEER_RANGE how many participants an address may have.
std::string render_profile(const std::string& text, const Team& team, const Computer& c);

}  // namespace coflow::tools

#pragma once
// A team's onboard computers on one machine, for the multi-computer tests: one network
// namespace per computer, each with a veth into a bridge in the operator's namespace (the
// "onboard network", 10.77.<net>.0/24), an address of its own and, where asked, an sshd bound
// to it with host and user keys made here. Its links can be made lossy, late and slow, or
// cut (coflow_netem, iptables, tc tbf), and their traffic counted. Everything is made by
// the constructor and removed by the destructor; nothing outside the namespaces is
// addressed. Needs root, iproute2, iptables (and openssh-server for ssh).
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "coflow/netem/impairment.hpp"
#include "coflow/testing/support.hpp"

namespace coflow::netem {

struct ComputerSpec {
  std::string name;                    // [A-Za-z0-9_-], the team file's
  std::vector<std::string> processes;  // the team file's ("sim", "planner", "agent 1", ...)
  // A second address for the simulator's flight-controller side (its onboard states and the
  // agents' commands: local on a real aircraft), so that a rule can tell that traffic from
  // what crosses the air (`flight_controller_address` in the team file).
  bool flight_controller_side{false};
  std::string ssh_alias;  // reached through this alias of the team's ssh config ("": host/key)
  // Environment of the sessions its sshd starts (SetEnv), for example a clock offset
  // (COFLOW_CLOCK_OFFSET_NS: docs/deployment.md, "Wi-Fi").
  std::map<std::string, std::string> env;
  bool restart_on_failure{false};  // `restart: on-failure` in the team file
};

// Bytes through a computer's uplink, IP level (iptables counters): in all, and of its
// flight-controller side (to or from any computer's flight-controller address).
struct LinkBytes {
  long long rx{0}, tx{0};
  long long rx_flight_controller{0}, tx_flight_controller{0};
  long long rx_air() const { return rx - rx_flight_controller; }
  long long tx_air() const { return tx - tx_flight_controller; }
};

class NetTeam {
 public:
  NetTeam(const std::filesystem::path& dir, std::vector<ComputerSpec> computers,
          bool with_ssh = true);
  ~NetTeam();
  NetTeam(const NetTeam&) = delete;
  NetTeam& operator=(const NetTeam&) = delete;

  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  int size() const { return static_cast<int>(specs_.size()); }
  const ComputerSpec& spec(int i) const { return specs_.at(static_cast<std::size_t>(i - 1)); }
  // What the next team_file() says of computer i's restarts (its sshd is unchanged).
  void set_restart_on_failure(int i, bool on) {
    specs_.at(static_cast<std::size_t>(i - 1)).restart_on_failure = on;
  }
  // Computer i (1-based): its address, flight-controller address ("" when none) and namespace.
  std::string address(int i) const;
  std::string flight_controller_address(int i) const;
  const std::string& ns(int i) const { return names_.at(static_cast<std::size_t>(i - 1)); }
  std::string hub_address() const { return address(254); }
  const std::string& hub() const { return hub_; }
  const std::filesystem::path& dir() const { return dir_; }
  // `ip` arguments that run `coflow launch args...` in the operator's namespace.
  std::vector<std::string> launcher(std::vector<std::string> args) const;
  // `ip` arguments that run `binary args...` in computer i's namespace.
  std::vector<std::string> in(int i, const std::string& binary,
                              std::vector<std::string> args) const;
  // An install folder: bin/ links to the built executables (what `cmake --install` puts
  // there) of this build, or of the build tree `build_dir`; without coflow_agent when
  // `with_agent` is false.
  std::filesystem::path install(const std::string& tag, bool with_agent = true,
                                const std::filesystem::path& build_dir = {}) const;
  // The team file of these computers (ssh, install, work, address, the shipped team
  // profile or `profile_file`, processes; `extra` lines go to the top), at
  // dir/team_<tag>.yaml.
  std::filesystem::path team_file(const std::string& tag,
                                  const std::vector<std::filesystem::path>& installs,
                                  const std::vector<std::string>& extra = {},
                                  const std::filesystem::path& profile_file = {}) const;
  // The ssh host line of computer i in the team file ("" for its address) can be replaced.
  void set_ssh_host(int i, const std::string& host) { ssh_host_[i] = host; }
  // The `coflow` that launches (another build's, whose pre-flight checks its versions).
  void set_launcher(const std::filesystem::path& coflow) { launcher_bin_ = coflow; }

  // Computer i's outgoing UDP goes through a coflow_netem with `p` (its flight-controller
  // traffic too when `flight_controller_too`; never that to or from `exempt` addresses).
  // Replaces an earlier impairment of it.
  bool impair(int i, const LinkImpairment& p, bool flight_controller_too = false,
              const std::vector<std::string>& exempt = {});
  // Stops computer i's emulator; its counters (one line of JSON), "" when none ran.
  std::string clear_impairment(int i);
  // Every UDP packet to and from computer i is dropped until restore(i): what crosses the
  // air (a Wi-Fi dropout; its flight-controller traffic, local on a real aircraft, goes on),
  // or everything with `flight_controller_too`.
  bool cut(int i, bool flight_controller_too = false);
  bool restore(int i);
  // Computer i's uplink sends at most `kbit_s` (tc tbf); 0 removes the limit.
  bool limit_rate(int i, double kbit_s);
  LinkBytes bytes(int i) const;

 private:
  bool make_keys();
  bool start_sshds();
  bool count_rules(int i);
  std::string veth(int i) const;

  std::filesystem::path dir_;
  std::vector<ComputerSpec> specs_;
  std::string net_, hub_, pid_, why_;
  std::vector<std::string> names_;
  std::map<int, std::string> ssh_host_;
  std::filesystem::path launcher_bin_;
  std::vector<std::unique_ptr<coflow::testing::Child>> sshd_;
  std::map<int, std::unique_ptr<coflow::testing::Child>> netem_;
  bool ok_{false};
};

// One command through /bin/sh with its output discarded; its exit status.
int sh(const std::string& command);
// A command's standard output.
std::string sh_output(const std::string& command);

}  // namespace coflow::netem

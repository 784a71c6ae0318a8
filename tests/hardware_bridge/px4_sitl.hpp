#pragma once
// Real PX4 software-in-the-loop for tests: the firmware folder (../shared/px4-sitl, README
// there), a private network namespace for the test process, and one PX4 SIH vehicle with its
// Micro XRCE-DDS Agent, started in a temporary folder and cleaned up whatever happens.
//
// Where the firmware is: $COFLOW_PX4_SITL, else COFLOW_PX4_SITL_DIR (CMake: ../shared/px4-sitl
// beside the checkout, a worktree's parents, or beside the clone's origin).
//
// Isolation: PX4's and the Agent's DDS discovery multicasts on lo, so the test process first
// moves into a network namespace of its own (enter_private_network) and routes multicast on
// its lo there; the host's interfaces and routes are never touched. PX4 keeps its daemon
// socket and lock in /tmp under fixed names (px4-sock-0, px4_lock-0): each PX4 gets a mount
// namespace whose /tmp is a folder of its own, so that two tests never share one.
#include <sys/types.h>

#include <string>
#include <vector>

#include "coflow/testing/support.hpp"

namespace coflow::testing::px4sitl {

// The firmware folder in use.
std::string sitl_dir();
// "" when release `release` ("1.14", "1.15", "1.16") and the Agent are there; otherwise one
// line saying what is missing (for GTEST_SKIP).
std::string missing(const std::string& release);

// Moves this process (call it from the main thread before any DDS participant exists) into
// a new network namespace with lo up and 224.0.0.0/4 routed on it. "" on success, otherwise
// why not (no privilege): the caller skips.
std::string enter_private_network();

// One process in its own process group, its output in a file.
class SitlProcess {
 public:
  SitlProcess() = default;
  ~SitlProcess() { kill_group(); }
  SitlProcess(const SitlProcess&) = delete;
  SitlProcess& operator=(const SitlProcess&) = delete;
  // argv[0] is the program; env entries "K=V" replace or add to ours; private_tmp: a folder
  // bind-mounted on /tmp in a mount namespace of the child's own ("" = none), in which
  // keep_path (a folder under /tmp) stays visible where it was.
  void start(const std::vector<std::string>& argv, const std::vector<std::string>& env,
             const std::string& cwd, const std::string& log_path, const std::string& private_tmp,
             std::string keep_path = "");
  // SIGKILL to the whole group, then reaped; safe to call twice.
  void kill_group();
  bool running();
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_{-1};
};

// A PX4 parameter set at start (after the airframe's defaults).
struct Px4Param {
  std::string name;
  std::string value;
};

// PX4 `release` (SIH quad, headless) and the Agent on UDP 8888, in a temporary folder that
// the destructor removes (after killing both process groups). Parameters reach 1.16 as
// PX4_PARAM_<name> (its rcS), 1.14 and 1.15 through a px4-rc.params of the test's own that
// their rcS sources from PATH.
class Px4Sitl {
 public:
  // PX4's DDS domain is `domain_id` (ROS_DOMAIN_ID: SITL's rcS sets UXRCE_DDS_DOM_ID from it,
  // over any parameter).
  Px4Sitl(const std::string& release, int domain_id, const std::vector<Px4Param>& params);
  ~Px4Sitl();
  Px4Sitl(const Px4Sitl&) = delete;
  Px4Sitl& operator=(const Px4Sitl&) = delete;

  void kill_agent() {
    if (agent_.pid() > 0) janitor_.track(agent_.pid());
    agent_.kill_group();
  }
  void start_agent();
  bool px4_running() { return px4_.running(); }
  const std::string& folder() const { return dir_; }
  // The last `lines` lines of PX4's and the Agent's logs, for a failure message.
  std::string log_tail(std::size_t lines = 40) const;
  // Whether PX4's log holds `needle` (a commander message, say).
  bool px4_log_has(const std::string& needle) const;

 private:
  // The Agent's Fast DDS shared-memory files outlive its SIGKILL (host-wide, not in the
  // network namespace): removed once it is gone.
  coflow::testing::ShmJanitor janitor_;
  std::string release_;
  std::string dir_;
  SitlProcess agent_;
  SitlProcess px4_;
};

}  // namespace coflow::testing::px4sitl

#pragma once
// The run layout: what a scenario (and the run's clock) makes of a flight, resolved once,
// before any process starts, from the sections that ask for it. Which process publishes each
// aircraft's onboard state and takes its commands, where the poses come from, which bridges
// run, and so the whole process list. `coflow run`, `coflow launch` and `coflow check` build
// their process lists from it; every process gets it through its context and picks its side
// objects once, in its constructor (docs/layout.md, "How a process is shaped"), so that no
// process reads another's section to guess, and no cycle asks which mode it is in.
//
//   px4:         the onboard side is PX4's: one coflow_px4_bridge per aircraft (and in
//                simulation the stand-in behind it, sim/px4_standin)
//   mocap:       {source: natnet | pcap | csv}: the poses are coflow_mocap_bridge's (NatNet
//                live, from Motive or from the simulator's `sim: {natnet: ...}`, or a recording)
//   arm_servos:  one coflow_arm_bridge per aircraft (DYNAMIXEL arm servos)
//   run: {standby_planner: true}: a second coflow_planner (--standby), the hot standby
// Pure: no DDS, no files (the sections are already read).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coflow/config/yaml_node.hpp"

namespace coflow::config {

enum class RunClock : std::uint8_t { kLockstep, kWall };

// Who is each aircraft's flight controller: publishes its onboard state (the estimate the
// agent flies) and takes its command.
enum class OnboardSide : std::uint8_t {
  kSimulator,  // the simulator's emulated flight controller, on coflow's topics
  kPx4,        // PX4 behind one coflow_px4_bridge per aircraft
};

// Where the agents' motion-capture poses come from.
enum class PoseSide : std::uint8_t {
  kSimulator,    // the simulator's emulated cameras, on the pose topic
  kMocapBridge,  // coflow_mocap_bridge (the simulator emits NatNet for it, or nobody: Motive
                 // or a recording)
};

// One coflow process of a flight.
struct RunProcess {
  enum class Role : std::uint8_t { kSim, kPlanner, kAgent, kMocapBridge, kPx4Bridge, kArmBridge };
  Role role{Role::kAgent};
  int id{0};  // per aircraft (agents and their bridges): 1..N; the planner: 0, 1 the standby
  std::string label() const;   // "sim", "planner", "agent 2", "mocap_bridge", "px4_bridge 2"
  std::string name() const;    // file-safe, and its DDS Security identity: "agent_2", ...
  std::string binary() const;  // "coflow_agent", "coflow_px4_bridge", ...
  // Its clean exit ends the run (the simulator owns time).
  bool ends_run() const { return role == Role::kSim; }
  bool operator==(const RunProcess& o) const { return role == o.role && id == o.id; }
};

struct RunLayout {
  RunClock clock{RunClock::kLockstep};
  int agents{0};
  OnboardSide onboard{OnboardSide::kSimulator};
  PoseSide poses{PoseSide::kSimulator};
  bool simulator_emits_natnet{false};  // `sim: {natnet: {enabled: true}}`
  bool arm_bridges{false};
  // `run: {standby_planner: true}`: a second planner, the hot standby (docs/failsafe.md).
  bool standby_planner{false};
  // Every process the flight needs, in start order: the simulator first (it owns time), the
  // planner, the agents, then the bridges.
  std::vector<RunProcess> processes;

  bool lockstep() const { return clock == RunClock::kLockstep; }
  bool through_px4() const { return onboard == OnboardSide::kPx4; }
  bool uses_mocap_bridge() const { return poses == PoseSide::kMocapBridge; }
  // Wall clock only: lockstep agents fly the onboard state of each tick (exact and
  // repeatable); the poses matter where the flight controller's estimate may not be trusted.
  bool agents_watch_poses() const { return !lockstep(); }
  // Lockstep, with the simulator as the flight controller: each agent's onboard state comes
  // in the tick's own sample (one sample a tick for the team, not one per agent).
  bool onboard_in_tick() const { return lockstep() && onboard == OnboardSide::kSimulator; }
  // The DDS Security identities of the flight: every process's, and the operator's tools.
  std::vector<std::string> identities() const;
};

std::optional<RunClock> parse_run_clock(std::string_view text);  // "lockstep" | "wall"
const char* to_string(RunClock c);

// From the scenario's root (already read and checked by its sections' loaders). Throws
// ConfigError naming the key when sections contradict each other.
RunLayout resolve_run_layout(const Node& root, int agents, RunClock clock);

}  // namespace coflow::config

#pragma once
// What every coflow process does before its loop: parse the common options, set up
// logging and signal handling, load and validate the scenario (exit 2 on bad input) and
// make the DDS participant. Each process's main.cpp then wires its core.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "coflow/config/run_layout.hpp"
#include "coflow/config/run_settings.hpp"
#include "coflow/config/yaml_node.hpp"
#include "coflow/dds/participant.hpp"
#include "coflow/dds/waiter.hpp"
#include "coflow/runtime/clock.hpp"
#include "coflow/runtime/process.hpp"
#include "coflow/scenario/scenario.hpp"

namespace coflow::node {

using RunSettings = config::RunSettings;
using config::load_run_settings;

struct CommonOptions {
  std::string scenario_file;
  std::string out_dir;  // summaries and recordings; "" = none
  std::string log_level{"info"};
  runtime::ClockMode clock{runtime::ClockMode::kLockstep};
  dds::ParticipantOptions dds;
  int id{0};  // agents: 1..N
  // The planner: 0 the primary, 1 the standby (--standby; docs/failsafe.md "A second planner").
  int planner_id{0};
  // How many times the run has started this process (--life): 2 and more after a restart
  // (restart: on-failure), which reads its state before it commands (docs/failsafe.md).
  int life{1};
  // The simulator: a second participant, of the same profile but bound to this address, for
  // its flight-controller side (what stands in for each aircraft's own flight controller,
  // local on a real aircraft), so that a rehearsal's link emulator or firewall can tell that
  // traffic from what crosses the air (team file: flight_controller_address). "" = one.
  std::string flight_controller_address;
};

class NodeContext {
 public:
  // `with_id`: the process takes --id (agents). Returns nullopt with `exit_code` set when
  // the process must end now (help, bad options: 2, bad scenario: 2).
  static std::unique_ptr<NodeContext> create(int argc, char** argv, const std::string& name,
                                             bool with_id, int& exit_code,
                                             bool with_flight_controller_side = false,
                                             bool with_standby = false);
  // A context from parts already checked (a test node with options of its own): logging,
  // signals and the participant as create() makes them. Throws dds::DdsError.
  static std::unique_ptr<NodeContext> make(const std::string& name, const CommonOptions& options,
                                           const scenario::Scenario& scenario,
                                           const RunSettings& run);

  const CommonOptions& options() const { return options_; }
  const scenario::Scenario& scenario() const { return scenario_; }
  const config::Node& config_root() const { return *root_; }
  const RunSettings& run() const { return run_; }
  // The flight's layout, resolved once from the scenario and the clock (run_layout.hpp): a
  // process picks its side objects from it in its constructor, never from another process's
  // section of the scenario.
  const config::RunLayout& layout() const { return layout_; }
  dds::Participant& participant() { return *participant_; }
  // The flight-controller side's participant: its own when the process has one, else the one.
  dds::Participant& flight_controller_participant() {
    return fc_participant_ ? *fc_participant_ : *participant_;
  }
  dds::Waiter& waiter() { return waiter_; }
  bool stop_requested() const { return stop_->stop_requested(); }
  void request_stop() { stop_->request_stop(); }
  bool lockstep() const { return options_.clock == runtime::ClockMode::kLockstep; }
  const std::string& name() const { return name_; }
  // "<out>/<file>" or "" when the process has no --out.
  std::string out_path(const std::string& file) const;

 private:
  NodeContext() = default;
  std::string name_;
  CommonOptions options_;
  scenario::Scenario scenario_;
  std::optional<config::Node> root_;
  RunSettings run_;
  config::RunLayout layout_;
  dds::Waiter waiter_;
  std::unique_ptr<runtime::SignalStop> stop_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Participant> fc_participant_;
};

// A process's own settings are unusable (a failsafe value out of range, say): exit 2 with
// this one line. Thrown by node constructors; node_main() reports it.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The setpoint topic's deadlines. With a standby planner (run.standby_planner) the leader writes
// every control tick, and the planners' and agents' endpoints ask for a sample within 1.5
// control periods: a silent leader's ownership of the exclusive topic then passes to the
// standby's forecast within that (docs/failsafe.md, "A second planner"). Else the defaults.
dds::QosTiming setpoint_timing(const NodeContext& ctx);

// Writes `json_text` to `path` atomically (temp file + rename), so a reader never sees
// half a file.
void write_text_file(const std::string& path, const std::string& json_text);

}  // namespace coflow::node

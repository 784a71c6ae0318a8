#pragma once
// coflow_sim: owns time. Each tick k it publishes the inputs of tick k (onboard states,
// motion-capture poses or NatNet frames, obstacle detections), then the tick itself, takes
// the agents' commands of tick k (lockstep: waits for every one, node::TickSource), records
// truth and advances the dynamics. Writes truth.csv and sim_summary.json. Which flight
// controller it stands in for and where its cameras' frames go are two side objects, picked
// once from the run layout (onboard_output.hpp, pose_output.hpp), and so is how it takes the
// leader's setpoint (setpoint_input.hpp), repeats the obstacles (obstacle_repeater.hpp) and
// reports its ticks (tick_report.hpp): the loop has no modes and asks no clock.
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coflow/dds/endpoints.hpp"
#include "coflow/node/context.hpp"
#include "coflow/node/tick_source.hpp"
#include "coflow/runtime/csv_recorder.hpp"
#include "coflow/sim/node/obstacle_repeater.hpp"
#include "coflow/sim/node/onboard_output.hpp"
#include "coflow/sim/node/pose_output.hpp"
#include "coflow/sim/node/setpoint_input.hpp"
#include "coflow/sim/node/sim_settings.hpp"
#include "coflow/sim/node/tick_report.hpp"
#include "coflow/sim/run_metrics.hpp"
#include "coflow/sim/simulator.hpp"

namespace coflow::sim {

class SimNode {
 public:
  explicit SimNode(node::NodeContext& ctx);
  int run();

 private:
  enum class Step : std::uint8_t { kNext, kEnd };
  bool discover();
  Step step(std::uint64_t k);
  // Ends the run: `why` is sim_summary.json's `end`.
  Step end_with(const std::string& why, bool failed);
  const msg::Clock& publish_inputs(std::uint64_t k);
  void apply(const msg::ActuatorCommand& c);
  // Records tick k; true when the run is over (arrived and settled, landed and at rest, or the
  // time limit).
  bool record(std::uint64_t k);
  void sense();
  nlohmann::json summary(double wall_s, std::uint64_t ticks) const;

  // The run's clock: sim time, plus the time the team waited on its stand for PX4 to arm.
  std::int64_t run_ns() const { return preflight_ns_ + sim_.time_ns(); }

  node::NodeContext& ctx_;
  const SimSettings settings_;
  Simulator sim_;
  const int n_;
  const double tick_s_;
  const std::uint64_t ticks_per_record_;
  std::unique_ptr<OnboardOutput> onboard_;  // before source_: it sets the answer window
  node::TickSource source_;
  std::unique_ptr<PoseOutput> poses_;
  dds::Writer<decltype(dds::kObstacleTopic)> obstacle_w_;
  dds::Writer<decltype(dds::kTruthTopic)> truth_w_;
  dds::Reader<decltype(dds::kSetpointTopic)> setpoint_r_;
  std::unique_ptr<SetpointInput> setpoint_;  // reads setpoint_r_
  std::unique_ptr<ObstacleRepeater> obstacles_;

  // The run's clock goes on while the team waits on its stand for PX4 to arm.
  std::int64_t preflight_ns_{0};
  // px4.arm_within_s is a person's time (an operator arming the team), counted on the host's
  // steady clock from the first tick on the stand: in lockstep the run's clock races ahead.
  bool on_stand_seen_{false};
  std::chrono::steady_clock::time_point stand_since_{};
  double stood_wall_s_{0.0};

  std::unique_ptr<runtime::CsvRecorder> truth_csv_;
  std::vector<double> row_;
  RunMetrics metrics_;
  // The leader senses from its desired centroid x_c^d (as `coflow plan` does), which the
  // planner publishes with every setpoint; `sim: {sense_from: payload}` uses the truth.
  ObstacleSensor sensor_;
  std::vector<Eigen::Vector3d> agent_pos_, grasp_pos_;

  MocapFrame frame_;  // reused: a frame is large
  ObstacleDetection det_;
  RotorVector rotors_;
  ArmCommand arm_;
  // The tick's sample, reused (it is large): in lockstep it carries each agent's answer to
  // the previous tick and each onboard state of this one (idl/clock.idl).
  msg::Clock tick_msg_;
  std::uint64_t mocap_frame_{0};
  std::uint32_t obstacles_known_{0};
  std::uint64_t command_faults_{0};
  double arrived_at_s_{-1.0};
  // Each agent's last command's health, and since when a landed team has rested.
  std::array<std::uint8_t, kMaxAgents> command_health_{};
  double landed_at_s_{-1.0};
  double landing_from_z_m_{NAN};  // [m] the payload's altitude when the team began to land
  std::string end_{"time limit"};
  bool failed_{false};
  std::unique_ptr<TickReport> ticks_;  // after source_, which it reports on
};

}  // namespace coflow::sim

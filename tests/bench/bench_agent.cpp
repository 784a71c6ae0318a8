// One full agent cycle (formation -> IK -> control -> mixing) and its pieces.
// Off the test path: built only with -DCOFLOW_BENCHMARKS=ON.
#include <benchmark/benchmark.h>

#include <cmath>

#include "coflow/agent/agent_core.hpp"
#include "coflow/agent/rotation.hpp"

namespace {

using namespace coflow;

scenario::Scenario make_scenario(scenario::Airframe frame, int dof, int agents) {
  scenario::Scenario s;
  s.team.agents = agents;
  s.manipulator.airframe = frame;
  s.manipulator.arm_dof = dof;
  s.manipulator.link_length_m.assign(static_cast<std::size_t>(dof), 0.2);
  s.manipulator.link_mass_kg.assign(static_cast<std::size_t>(dof), 0.1);
  s.manipulator.joint_min_rad.assign(static_cast<std::size_t>(dof), -2.6);
  s.manipulator.joint_max_rad.assign(static_cast<std::size_t>(dof), 2.6);
  return s;
}

agent::AgentInput make_input(int dof, int agents) {
  agent::AgentInput in;
  in.setpoint.position_m = Eigen::Vector3d(1.0, 0.5, 1.0);
  in.setpoint.velocity_mps = Eigen::Vector3d(0.5, 0.2, 0.0);
  in.setpoint.acceleration_mps2 = Eigen::Vector3d(0.1, -0.2, 0.0);
  for (int k = 1; k < agents; ++k) {
    in.peer_target_m[static_cast<std::size_t>(k)] = Eigen::Vector3d(1.6 + 0.01 * k, 0.5, 1.0);
    in.peer_valid[static_cast<std::size_t>(k)] = true;
  }
  in.state.position_m = Eigen::Vector3d(0.2, 0.5, 1.05);
  in.state.velocity_mps = Eigen::Vector3d(0.4, 0.1, 0.0);
  in.state.rotation = agent::rotation_from_euler(0.05, -0.03, 0.1);
  in.state.angular_velocity_rad_s = Eigen::Vector3d(0.1, -0.2, 0.05);
  in.state.joints_rad = agent::VectorJ::Constant(dof, 0.1);
  in.state.joint_rates_rad_s = agent::VectorJ::Constant(dof, 0.05);
  return in;
}

void BM_AgentCycle(benchmark::State& state) {
  const auto frame = state.range(0) == 6 ? scenario::Airframe::kHex : scenario::Airframe::kQuadX;
  const int dof = static_cast<int>(state.range(1));
  const int agents = static_cast<int>(state.range(2));
  agent::AgentCore core(agent::make_agent_config(make_scenario(frame, dof, agents), 0));
  agent::AgentInput in = make_input(dof, agents);
  core.reset(in.state);
  double t = 0.0;
  for (auto _ : state) {
    in.setpoint.position_m.x() = 1.0 + 0.5 * t;  // keep the inputs changing
    t += 0.01;
    agent::ActuatorCommand cmd = core.step(in, 0.01);
    benchmark::DoNotOptimize(cmd);
  }
}
// rotors, arm DOF, agents: the paper's simulation (quad, 2-DOF, 2), its experiment
// (hex, 1-DOF, 2), and the largest arm.
BENCHMARK(BM_AgentCycle)
    ->Args({4, 2, 2})
    ->Args({6, 1, 2})
    ->Args({6, 6, 8})
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true)
    ->ComputeStatistics("max", [](const std::vector<double>& v) {
      double m = 0.0;
      for (double x : v) m = std::max(m, x);
      return m;
    });

void BM_Dynamics(benchmark::State& state) {
  const int dof = static_cast<int>(state.range(0));
  const auto s = make_scenario(scenario::Airframe::kQuadX, dof, 2);
  const agent::AgentConfig c = agent::make_agent_config(s, 0);
  const agent::DynamicsModel model(c.manipulator, c.payload);
  agent::VectorQ q = agent::VectorQ::Constant(model.dof(), 0.1),
                 qd = agent::VectorQ::Constant(model.dof(), 0.2);
  agent::DynamicsTerms terms;
  for (auto _ : state) {
    model.compute(q, qd, terms);
    benchmark::DoNotOptimize(terms.D.data());
    q[0] += 1e-9;
  }
}
BENCHMARK(BM_Dynamics)->Arg(1)->Arg(2)->Arg(6)->Unit(benchmark::kMicrosecond);

void BM_Mixer(benchmark::State& state) {
  const auto s = make_scenario(scenario::Airframe::kHex, 1, 2);
  const agent::Mixer mixer(agent::rotor_params_from(s.manipulator));
  double thrust = 20.0;
  for (auto _ : state) {
    agent::MixerOutput out = mixer.mix(thrust, Eigen::Vector3d(0.5, -0.3, 3.0));  // saturating yaw
    benchmark::DoNotOptimize(out);
    thrust += 1e-9;
  }
}
BENCHMARK(BM_Mixer)->Unit(benchmark::kMicrosecond);

void BM_InverseKinematics(benchmark::State& state) {
  const auto s = make_scenario(scenario::Airframe::kQuadX, 2, 2);
  const agent::ArmParams arm = agent::manipulator_params_from(s.manipulator).arm;
  agent::EndEffectorTarget t;
  t.position_m = Eigen::Vector3d(1.0, 0.0, 1.0);
  agent::VectorJ nominal(2);
  nominal << 0.5, -0.5;
  for (auto _ : state) {
    agent::IkSolution sol = agent::inverse_kinematics(arm, t, 0.05, -0.04, nominal);
    benchmark::DoNotOptimize(sol);
    t.position_m.x() += 1e-9;
  }
}
BENCHMARK(BM_InverseKinematics)->Unit(benchmark::kMicrosecond);

}  // namespace

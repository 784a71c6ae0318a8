// Speed of the dynamics core: one 1 ms step of N agents plus payload (all its substeps).
// Real-time factor = 1 ms / (time per step); the brief asks for >= 1000 with 2 agents.
#include <benchmark/benchmark.h>

#include "coflow/sim/simulator.hpp"

namespace {

coflow::scenario::Scenario scenario_with(int agents, bool hex, int dof) {
  coflow::scenario::Scenario s;
  s.start_m = {0.0, 0.0};
  s.goal_m = {6.0, 0.0};
  s.team.agents = agents;
  if (hex) {
    s.manipulator.airframe = coflow::scenario::Airframe::kHex;
    s.manipulator.body_mass_kg = 2.3;
  }
  s.manipulator.arm_dof = dof;
  s.manipulator.link_length_m.assign(static_cast<std::size_t>(dof), 0.2);
  s.manipulator.link_mass_kg.assign(static_cast<std::size_t>(dof), 0.1);
  s.manipulator.joint_min_rad.assign(static_cast<std::size_t>(dof), -2.6);
  s.manipulator.joint_max_rad.assign(static_cast<std::size_t>(dof), 2.6);
  // The payload that follows the team, as the scenario loader gives it: the bar for two,
  // the plate spanning the grasp polygon for more (0.25 kg per grasp point).
  s.payload = coflow::scenario::default_payload(s.team);
  return s;
}

void run(benchmark::State& state, const coflow::scenario::Scenario& s, int substeps = 0) {
  coflow::sim::SimConfig c;  // defaults: 1 kHz, mocap noise on, downwash on, no wind
  c.substeps = substeps;     // 0: automatic (1 for every default team)
  coflow::sim::Simulator sim(s, c);
  // Slightly off hover so that the state keeps changing (no denormal/zero shortcuts).
  for (int id = 1; id <= sim.agent_count(); ++id) {
    coflow::sim::ArmCommand arm;
    arm.value = sim.hover(id).joint_rad;
    sim.apply_command(id, sim.hover(id).rotor_speed_rad_s * (1.0 + 0.001 * id), arm);
  }
  coflow::sim::MocapFrame frame;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sim.step());
    while (sim.poll_mocap(frame)) benchmark::DoNotOptimize(frame);
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  // Simulated seconds per wall second = real-time factor.
  state.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * sim.step_s(), benchmark::Counter::kIsRate);
  state.counters["substeps"] = sim.substeps();
  state.counters["stability_number"] = sim.stability_number();
}

// N quadrotors with 2-DOF arms (the paper's simulation), every default: N = 2 ... 16.
void BM_SimStep_Quad2Dof(benchmark::State& st) {
  run(st, scenario_with(static_cast<int>(st.range(0)), false, 2));
}
void BM_SimStep_2Hex1Dof(benchmark::State& st) { run(st, scenario_with(2, true, 1)); }
void BM_SimStep_8Quad6Dof(benchmark::State& st) { run(st, scenario_with(8, false, 6)); }
// Four quadrotors carrying a payload given with a bar's inertia: the stability number per
// 1 ms step is 4.6, so the simulator takes 8 substeps (what it costs when a scenario
// overrides the default payload), and the same team forced to a given count.
void BM_SimStep_4Quad2Dof_BarPayload(benchmark::State& st) {
  coflow::scenario::Scenario s = scenario_with(4, false, 2);
  s.payload = coflow::scenario::Payload{};
  run(st, s);
}
void BM_SimStep_4Quad2Dof_ForcedSubsteps(benchmark::State& st) {
  run(st, scenario_with(4, false, 2), static_cast<int>(st.range(0)));
}

}  // namespace

BENCHMARK(BM_SimStep_Quad2Dof)->Arg(2)->Arg(3)->Arg(4)->Arg(8)->Arg(16);
BENCHMARK(BM_SimStep_2Hex1Dof);
BENCHMARK(BM_SimStep_8Quad6Dof);
BENCHMARK(BM_SimStep_4Quad2Dof_BarPayload);
BENCHMARK(BM_SimStep_4Quad2Dof_ForcedSubsteps)->Arg(1)->Arg(2)->Arg(4)->Arg(8);

// Speed of the dynamics core: one 1 ms integration step of N agents plus payload.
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
  if (agents > 2) {
    // A plate held at the corners of the formation polygon (radius R): a bar's inertia
    // would make its roll mode too stiff for the 1 ms step.
    const double r = coflow::scenario::formation_radius_m(s.team);
    const double m = s.payload.mass_kg;
    s.payload.inertia_kgm2 = {m * r * r / 4.0, m * r * r / 4.0, m * r * r / 2.0};
  }
  return s;
}

void run(benchmark::State& state, const coflow::scenario::Scenario& s) {
  coflow::sim::SimConfig c;  // defaults: 1 kHz, mocap noise on, downwash on, no wind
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
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
  // Simulated seconds per wall second = real-time factor.
  state.counters["realtime_factor"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * sim.step_s(), benchmark::Counter::kIsRate);
}

void BM_SimStep_2Quad2Dof(benchmark::State& st) { run(st, scenario_with(2, false, 2)); }
void BM_SimStep_2Hex1Dof(benchmark::State& st) { run(st, scenario_with(2, true, 1)); }
void BM_SimStep_4Quad2Dof(benchmark::State& st) { run(st, scenario_with(4, false, 2)); }
void BM_SimStep_8Quad6Dof(benchmark::State& st) { run(st, scenario_with(8, false, 6)); }

}  // namespace

BENCHMARK(BM_SimStep_2Quad2Dof);
BENCHMARK(BM_SimStep_2Hex1Dof);
BENCHMARK(BM_SimStep_4Quad2Dof);
BENCHMARK(BM_SimStep_8Quad6Dof);

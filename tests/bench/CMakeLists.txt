# Benchmarks (off the test path; only with -DCOFLOW_BENCHMARKS=ON). Append one
# coflow_add_benchmark per component.
coflow_add_benchmark(NAME bench_mocap SOURCES bench_mocap.cpp LIBS coflow::mocap_core)
coflow_add_benchmark(NAME bench_sim SOURCES bench_sim.cpp LIBS coflow::sim_core)
coflow_add_benchmark(NAME bench_agent SOURCES bench_agent.cpp LIBS coflow::agent_core)
coflow_add_benchmark(NAME bench_planner SOURCES bench_planner.cpp LIBS coflow::planner_core)
if(TARGET coflow_mocap_adapter)
  coflow_add_benchmark(NAME bench_bridge SOURCES bench_bridge.cpp LIBS coflow_mocap_adapter coflow::runtime)
endif()
coflow_add_benchmark(NAME bench_dds_hop SOURCES bench_dds_hop.cpp LIBS coflow::dds)

# Benchmarks (off the test path; only with -DCOFLOW_BENCHMARKS=ON). Append one
# coflow_add_benchmark per component.
coflow_add_benchmark(NAME bench_mocap SOURCES bench_mocap.cpp LIBS coflow::mocap_core)
coflow_add_benchmark(NAME bench_sim SOURCES bench_sim.cpp LIBS coflow::sim_core)
coflow_add_benchmark(NAME bench_agent SOURCES bench_agent.cpp LIBS coflow::agent_core)
coflow_add_benchmark(NAME bench_planner SOURCES bench_planner.cpp LIBS coflow::planner_core)
if(TARGET coflow_mocap_node)
  coflow_add_benchmark(NAME bench_bridge SOURCES bench_bridge.cpp LIBS coflow_mocap_node coflow::runtime)
endif()
if(TARGET coflow_sim AND TARGET coflow_agent AND TARGET coflow_planner AND TARGET coflow::test_support)
  find_package(nlohmann_json REQUIRED)
  # run_registry.cpp: the bench finds its run's partition as the tools do.
  coflow_add_benchmark(NAME bench_pipeline SOURCES bench_pipeline.cpp ${PROJECT_SOURCE_DIR}/tools/coflow/run_registry.cpp
    LIBS coflow::dds coflow::runtime coflow::test_support coflow::security_tool nlohmann_json::nlohmann_json)
  if(TARGET bench_pipeline)
    target_compile_definitions(bench_pipeline PRIVATE COFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      COFLOW_BINARY_DIR="${PROJECT_BINARY_DIR}")
    target_include_directories(bench_pipeline PRIVATE ${PROJECT_SOURCE_DIR}/tools/coflow)
    add_dependencies(bench_pipeline coflow coflow_sim coflow_agent coflow_planner)
  endif()
endif()
if(TARGET coflow_mcap AND TARGET coflow AND TARGET coflow::test_support)
  # The recorder's cost (docs/recording.md): the MCAP write path, and a recorded 16-agent flight.
  find_package(nlohmann_json REQUIRED)
  coflow_add_benchmark(NAME bench_record SOURCES bench_record.cpp
    LIBS coflow::mcap coflow::test_support nlohmann_json::nlohmann_json)
  if(TARGET bench_record)
    target_compile_definitions(bench_record PRIVATE COFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(bench_record coflow coflow_sim coflow_agent coflow_planner)
  endif()
endif()
coflow_add_benchmark(NAME bench_dds_hop SOURCES bench_dds_hop.cpp LIBS coflow::dds)
if(TARGET coflow_security_tool)
  coflow_add_benchmark(NAME bench_security SOURCES bench_security.cpp LIBS coflow::dds coflow::security_tool)
endif()
# Flights over emulated Wi-Fi (docs/deployment.md, "Wi-Fi"): `coflow launch` across network
# namespaces with lossy, late and cut links, many flights per condition (root; minutes).
if(COFLOW_BENCHMARKS AND TARGET coflow_net_team AND TARGET coflow_sim)
  add_executable(coflow_wifi_trials wifi_trials.cpp)
  target_link_libraries(coflow_wifi_trials PRIVATE coflow::net_team coflow::warnings)
  target_compile_definitions(coflow_wifi_trials PRIVATE COFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(coflow_wifi_trials coflow coflow_sim coflow_agent coflow_planner coflow_netem)
endif()

# coflow_sim_core: coupled dynamics of N aerial manipulators and one payload, plus
# motion-capture and obstacle-sensing emulation. Pure library (no DDS, clock, I/O).
add_library(coflow_sim_core
  src/agent_model.cpp
  src/environment.cpp
  src/grasp.cpp
  src/initial_state.cpp
  src/mocap_emulator.cpp
  src/obstacle_sensor.cpp
  src/position_hold.cpp
  src/simulator.cpp)
add_library(coflow::sim_core ALIAS coflow_sim_core)
target_include_directories(coflow_sim_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_sim_core PUBLIC Eigen3::Eigen coflow::scenario PRIVATE coflow::geometry coflow::warnings)
# The step is the simulator's hot loop (benchmark: tests/bench/bench_sim.cpp); -O3 lets
# GCC unroll the fixed-size loops of the per-agent dynamics. Portable (no -march).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(coflow_sim_core PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
endif()

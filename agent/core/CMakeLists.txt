# coflow_agent_core: formation, kinematics, decentralized dynamics, tracking control and
# motor mixing of one aerial manipulator (paper eqs. 1-11, 26-28). Pure: no DDS, no I/O. The
# rotors and the mixer are coflow::vehicle_model's (runtime/vehicle), shared with the PX4 core.
add_library(coflow_agent_core
  src/params.cpp
  src/kinematics.cpp
  src/formation.cpp
  src/dynamics.cpp
  src/controller.cpp
  src/agent_core.cpp
  src/failsafe.cpp
  src/carry_forward.cpp)
add_library(coflow::agent_core ALIAS coflow_agent_core)
target_include_directories(coflow_agent_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_agent_core PUBLIC Eigen3::Eigen coflow::scenario coflow::geometry coflow::vehicle_model PRIVATE coflow::warnings)

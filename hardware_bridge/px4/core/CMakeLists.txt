# coflow_px4_core: what the PX4 bridge computes, with no DDS and no clock: frames (ENU/FLU <->
# NED/FRD), rotor and wrench normalisation, motor order, sample checks, the offboard and arming
# state machine, the land detector. Links coflow::vehicle_model for coflow's rotor model.
add_library(coflow_px4_core
  src/release.cpp
  src/frames.cpp
  src/rotor_normalisation.cpp
  src/motor_map.cpp
  src/wrench_normalisation.cpp
  src/odometry.cpp
  src/status.cpp
  src/land_detector.cpp
  src/offboard_arming.cpp
  src/setpoints.cpp)
add_library(coflow::px4_core ALIAS coflow_px4_core)
target_include_directories(coflow_px4_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_px4_core PUBLIC Eigen3::Eigen coflow::scenario coflow::vehicle_model
                                      PRIVATE coflow::warnings)

# coflow_px4_settings: the scenario's `px4:` section (a YAML node in, one-line errors out), read
# by the bridge, the simulator's PX4 side and the tools' check alike.
add_library(coflow_px4_settings src/settings.cpp)
add_library(coflow::px4_settings ALIAS coflow_px4_settings)
target_link_libraries(coflow_px4_settings PUBLIC coflow::px4_core coflow::config PRIVATE coflow::warnings)

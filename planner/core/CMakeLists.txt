# coflow_planner_core: pure library (no DDS, no clock, no I/O), Eigen fixed-size types.
add_library(coflow_planner_core
  src/activation.cpp
  src/centroid_planner.cpp
  src/decided_planner.cpp
  src/flow_field.cpp
  src/filter.cpp
  src/planner.cpp
  src/offline.cpp
  src/sighting_velocity.cpp
  src/team_watch.cpp)
add_library(coflow::planner_core ALIAS coflow_planner_core)
target_include_directories(coflow_planner_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_planner_core PUBLIC Eigen3::Eigen coflow::scenario PRIVATE coflow::warnings)

set(_planner_test_sources
  activation_test.cpp
  decided_planner_test.cpp
  flow_field_test.cpp
  moving_obstacle_test.cpp
  planner_test.cpp
  properties_test.cpp
  team_watch_test.cpp)
set(_planner_test_libs coflow::planner_core coflow::malloc_counter)
# `coflow plan` (run_plan_command) needs the config library (yaml-cpp).
if(TARGET coflow::planner_offline)
  list(APPEND _planner_test_sources plan_command_test.cpp)
  find_package(nlohmann_json 3 REQUIRED)
  list(APPEND _planner_test_libs coflow::planner_offline nlohmann_json::nlohmann_json)
endif()
coflow_add_test(NAME planner_tests SOURCES ${_planner_test_sources} LIBS ${_planner_test_libs})

# The baselines, the CentroidPlanner interface and `coflow compare` (docs/comparison.md).
if(TARGET coflow::planner_compare)
  coflow_add_test(NAME planner_baselines_tests
    SOURCES baselines_test.cpp centroid_planner_test.cpp compare_test.cpp
    LIBS coflow::planner_compare coflow::planner_baselines coflow::planner_offline
         coflow::malloc_counter nlohmann_json::nlohmann_json
    TIMEOUT 300)
endif()

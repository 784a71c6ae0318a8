# coflow_planner_compare: the comparison behind `coflow compare` (results and the text of
# its tables; a clock times each replan). It reads scenario files and writes none: the
# command (tools/coflow/compare_cmd.cpp) owns the folders, the files and the figures.
find_package(nlohmann_json 3 REQUIRED)
add_library(coflow_planner_compare src/compare.cpp src/fly.cpp src/scenarios.cpp src/tables.cpp)
add_library(coflow::planner_compare ALIAS coflow_planner_compare)
target_include_directories(coflow_planner_compare PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_planner_compare
  PUBLIC coflow::planner_baselines coflow::planner_offline coflow::config
  PRIVATE nlohmann_json::nlohmann_json coflow::warnings)
# The paper's scenarios: the source tree's deploy/ first, then the install prefix.
target_compile_definitions(coflow_planner_compare PRIVATE
  COFLOW_SCENARIOS_SOURCE="${PROJECT_SOURCE_DIR}/deploy/scenarios"
  COFLOW_SCENARIOS_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/coflow/scenarios")

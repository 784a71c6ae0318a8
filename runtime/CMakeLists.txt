# coflow_scenario: pure scenario data and validation (cores may link it).
add_library(coflow_scenario scenario/src/scenario.cpp)
add_library(coflow::scenario ALIAS coflow_scenario)
target_include_directories(coflow_scenario PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/scenario/include>)
target_link_libraries(coflow_scenario PUBLIC Eigen3::Eigen PRIVATE coflow::warnings)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/config/src/node.cpp")
  find_package(yaml-cpp REQUIRED)
  # coflow_config: YAML files -> validated structs, one-line errors (file I/O: not a core).
  add_library(coflow_config config/src/node.cpp config/src/scenario_loader.cpp)
  add_library(coflow::config ALIAS coflow_config)
  target_include_directories(coflow_config PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/config/include>)
  target_link_libraries(coflow_config PUBLIC coflow::scenario PRIVATE yaml-cpp coflow::warnings)
endif()

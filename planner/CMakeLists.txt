# Leader planner: pure core (flow field, VCC, arrival, filter) and the offline `coflow plan`.
add_subdirectory(core)
if(TARGET coflow::config)
  add_subdirectory(offline)
endif()
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt" AND COFLOW_WITH_DDS)
  add_subdirectory(node)
endif()

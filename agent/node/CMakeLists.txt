# coflow_agent: one manipulator's process (DDS) around agent/core.
if(NOT COFLOW_WITH_DDS)
  return()
endif()
find_package(nlohmann_json REQUIRED)
add_executable(coflow_agent main.cpp agent_node.cpp adapter.cpp)
target_link_libraries(coflow_agent PRIVATE coflow::agent_core coflow::node
                                           nlohmann_json::nlohmann_json coflow::warnings)
install(TARGETS coflow_agent RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# coflow_agent: one manipulator's process (DDS) around agent/core.
if(NOT COFLOW_WITH_DDS)
  return()
endif()
# The agent's settings (no DDS): the tools check a scenario's agent sections with them.
add_library(coflow_agent_settings agent_settings.cpp)
add_library(coflow::agent_settings ALIAS coflow_agent_settings)
target_include_directories(coflow_agent_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coflow_agent_settings PUBLIC coflow::agent_core coflow::config PRIVATE coflow::warnings)
# The node as a library, so that tests reach its adapter.
add_library(coflow_agent_node agent_node.cpp adapter.cpp input_timing.cpp)
add_library(coflow::agent_node ALIAS coflow_agent_node)
target_include_directories(coflow_agent_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coflow_agent_node PUBLIC coflow::agent_core coflow::agent_settings coflow::node
                                        PRIVATE coflow::warnings)
add_executable(coflow_agent main.cpp)
target_link_libraries(coflow_agent PRIVATE coflow::agent_node coflow::warnings)
install(TARGETS coflow_agent RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

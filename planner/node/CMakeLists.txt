# coflow_planner: the leader process (DDS) around planner/core.
find_package(nlohmann_json REQUIRED)
add_executable(coflow_planner main.cpp planner_node.cpp adapter.cpp)
target_link_libraries(coflow_planner PRIVATE coflow::planner_core coflow_planner_offline coflow::node
                                             nlohmann_json::nlohmann_json coflow::warnings)
install(TARGETS coflow_planner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# coflow_planner: the leader process (DDS) around planner/core.
add_library(coflow_planner_node planner_node.cpp adapter.cpp)
add_library(coflow::planner_node ALIAS coflow_planner_node)
target_include_directories(coflow_planner_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coflow_planner_node PUBLIC coflow::planner_core coflow::planner_baselines coflow_planner_offline coflow::node
                                          PRIVATE coflow::warnings)
add_executable(coflow_planner main.cpp)
target_link_libraries(coflow_planner PRIVATE coflow::planner_node coflow::warnings)
install(TARGETS coflow_planner RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

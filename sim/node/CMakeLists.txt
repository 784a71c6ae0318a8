# coflow_sim: the simulator process (DDS) around sim/core.
find_package(nlohmann_json REQUIRED)
# The simulator's settings (no DDS): the tools check a scenario's `sim:` section with them.
add_library(coflow_sim_settings sim_settings.cpp)
add_library(coflow::sim_settings ALIAS coflow_sim_settings)
target_include_directories(coflow_sim_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coflow_sim_settings PUBLIC coflow::sim_core coflow::config PRIVATE coflow::warnings)

# The node as a library, so that tests reach its adapter.
add_library(coflow_sim_node sim_node.cpp adapter.cpp px4_side.cpp onboard_output.cpp pose_output.cpp
                            setpoint_input.cpp obstacle_repeater.cpp tick_report.cpp)
add_library(coflow::sim_node ALIAS coflow_sim_node)
target_include_directories(coflow_sim_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coflow_sim_node PUBLIC coflow::sim_core coflow::sim_settings coflow::run_metrics coflow::node
                                      coflow::px4_io coflow::px4_standin coflow::px4_settings
                                      coflow::mocap_io PRIVATE coflow::warnings)
add_executable(coflow_sim main.cpp)
target_link_libraries(coflow_sim PRIVATE coflow::sim_node coflow::warnings)
install(TARGETS coflow_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

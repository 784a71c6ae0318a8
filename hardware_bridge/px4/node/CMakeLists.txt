# coflow_px4_bridge: one vehicle's PX4 on coflow's topics (docs/hardware.md).
add_library(coflow_px4_bridge_options bridge_options.cpp)
add_library(coflow::px4_bridge_options ALIAS coflow_px4_bridge_options)
target_include_directories(coflow_px4_bridge_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coflow_px4_bridge_options PUBLIC coflow::px4_core coflow::px4_settings PRIVATE coflow::warnings)
add_library(coflow_px4_bridge_node px4_bridge_node.cpp bridge_clock.cpp)
add_library(coflow::px4_bridge_node ALIAS coflow_px4_bridge_node)
target_include_directories(coflow_px4_bridge_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coflow_px4_bridge_node PUBLIC coflow::px4_io coflow::px4_bridge_options coflow::node
                                             PRIVATE coflow::warnings)
add_executable(coflow_px4_bridge main.cpp)
target_link_libraries(coflow_px4_bridge PRIVATE coflow::px4_bridge_node coflow::warnings)
install(TARGETS coflow_px4_bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# coflow_mocap_bridge: motion capture (NatNet or a capture) -> the DDS pose topic.
find_package(nlohmann_json REQUIRED)
# The `mocap:` section (no DDS): the tools check a scenario's bridge settings with it.
add_library(coflow_mocap_settings bridge_settings.cpp)
add_library(coflow::mocap_settings ALIAS coflow_mocap_settings)
target_include_directories(coflow_mocap_settings PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coflow_mocap_settings PUBLIC coflow::mocap_io coflow::config PRIVATE coflow::warnings)
# The node as a library, so that tests reach its adapter.
add_library(coflow_mocap_node bridge_node.cpp adapter.cpp replay_clock.cpp)
add_library(coflow::mocap_node ALIAS coflow_mocap_node)
target_include_directories(coflow_mocap_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coflow_mocap_node PUBLIC coflow::mocap_core coflow::mocap_settings coflow::node
                                        PRIVATE coflow::warnings)
add_executable(coflow_mocap_bridge main.cpp)
target_link_libraries(coflow_mocap_bridge PRIVATE coflow::mocap_node coflow::warnings)
install(TARGETS coflow_mocap_bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

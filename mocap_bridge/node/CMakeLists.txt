# coflow_mocap_bridge: motion capture (NatNet or a capture) -> the DDS pose topic.
find_package(nlohmann_json REQUIRED)
add_executable(coflow_mocap_bridge bridge_node.cpp bridge_settings.cpp)
target_link_libraries(coflow_mocap_bridge PRIVATE coflow::mocap_io coflow::node
                                                  nlohmann_json::nlohmann_json coflow::warnings)
install(TARGETS coflow_mocap_bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

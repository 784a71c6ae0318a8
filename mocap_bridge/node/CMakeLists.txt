# coflow_mocap_bridge: motion capture (NatNet or a capture) -> the DDS pose topic.
find_package(nlohmann_json REQUIRED)
add_library(coflow_mocap_adapter adapter.cpp)
target_include_directories(coflow_mocap_adapter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coflow_mocap_adapter PUBLIC coflow::mocap_core coflow::dds PRIVATE coflow::warnings)
add_executable(coflow_mocap_bridge bridge_node.cpp bridge_settings.cpp)
target_link_libraries(coflow_mocap_bridge PRIVATE coflow_mocap_adapter coflow::mocap_io coflow::node
                                                  nlohmann_json::nlohmann_json coflow::warnings)
install(TARGETS coflow_mocap_bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

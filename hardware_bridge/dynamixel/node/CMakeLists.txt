# coflow_arm_bridge: one agent's DYNAMIXEL arm servos on coflow's topics (docs/hardware.md).
add_executable(coflow_arm_bridge main.cpp arm_bridge_node.cpp)
target_include_directories(coflow_arm_bridge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(coflow_arm_bridge PRIVATE coflow::dynamixel_io coflow::node coflow::warnings)
install(TARGETS coflow_arm_bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

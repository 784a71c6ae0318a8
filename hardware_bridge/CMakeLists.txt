# Hardware bridges: PX4 over uXRCE-DDS and Dynamixel Protocol 2.0 arm servos. Each has a pure
# core (frames, normalisation, state machines, packet codec) and an io layer (PX4's DDS types,
# the serial port), and the processes (px4/node: coflow_px4_bridge, dynamixel/node: coflow_arm_bridge).
add_subdirectory(px4/core)
add_subdirectory(dynamixel/core)
add_subdirectory(dynamixel/io)
if(COFLOW_WITH_DDS)
  # PX4's wire types live under idl/px4/ (one folder per release); they are built only with
  # this component, so a partial build without hardware_bridge does not pay for them.
  add_subdirectory("${PROJECT_SOURCE_DIR}/idl/px4" "${PROJECT_BINARY_DIR}/idl/px4")
  add_subdirectory(px4/io)
  add_subdirectory(px4/node)
  add_subdirectory(dynamixel/node)
endif()

# Hardware bridges: PX4 core and wire types, the PX4 stand-in model, Dynamixel codec and bus.
set(px4_core_sources px4_frames_test.cpp px4_actuation_test.cpp px4_arming_test.cpp
                      px4_odometry_test.cpp)
set(px4_core_libs coflow::px4_core coflow::geometry)
if(TARGET coflow::sim_core)  # the rotor-order cross-check needs the simulator's model
  list(APPEND px4_core_sources px4_rotor_order_test.cpp)
  list(APPEND px4_core_libs coflow::sim_core)
endif()
coflow_add_test(NAME px4_core_tests SOURCES ${px4_core_sources} LIBS ${px4_core_libs} LABELS hardware)

if(COFLOW_WITH_DDS AND TARGET coflow::px4_io)
  coflow_add_test(NAME px4_io_tests
    SOURCES px4_wire_test.cpp px4_convert_test.cpp px4_topics_test.cpp
    LIBS coflow::px4_io coflow::msgs
    LABELS hardware)
  coflow_add_test(NAME px4_dds_tests
    SOURCES px4_dds_test.cpp
    LIBS coflow::px4_io coflow::test_support
    LABELS hardware TIMEOUT 60)
endif()

if(TARGET coflow::px4_standin)
  coflow_add_test(NAME px4_standin_tests
    SOURCES px4_standin_test.cpp
    LIBS coflow::px4_standin coflow::px4_core
    LABELS hardware)
endif()

coflow_add_test(NAME dynamixel_tests
  SOURCES dynamixel_codec_test.cpp dynamixel_arm_test.cpp dynamixel_bus_test.cpp servo_emulator.cpp
  LIBS coflow::dynamixel_io coflow::dynamixel_core coflow::config Threads::Threads
  LABELS hardware)

# Separate binary: it interposes malloc to count allocations.
if(TARGET coflow::px4_standin)
  coflow_add_test(NAME hardware_alloc_tests
    SOURCES hardware_no_alloc_test.cpp
    LIBS coflow::px4_core coflow::px4_standin coflow::dynamixel_core coflow::malloc_counter
    LABELS hardware)
endif()

# The processes: coflow_arm_bridge against the pty servo emulator; coflow_px4_bridge's bad input.
find_package(nlohmann_json REQUIRED)
if(TARGET coflow_arm_bridge)
  coflow_add_test(NAME arm_bridge_tests
    SOURCES arm_bridge_test.cpp servo_emulator.cpp
    LIBS coflow::dynamixel_core coflow::dds coflow::msgs coflow::test_support nlohmann_json::nlohmann_json Threads::Threads
    LABELS hardware TIMEOUT 180)
  add_dependencies(arm_bridge_tests coflow_arm_bridge)
endif()
if(TARGET coflow_px4_bridge)
  coflow_add_test(NAME px4_bridge_tests
    SOURCES px4_bridge_test.cpp
    LIBS coflow::px4_io coflow::test_support nlohmann_json::nlohmann_json
    LABELS hardware TIMEOUT 120)
  add_dependencies(px4_bridge_tests coflow_px4_bridge)
  if("tools" IN_LIST COFLOW_COMPONENTS)
    add_dependencies(px4_bridge_tests coflow)  # coflow mission hears the bridge's refusal
  endif()
endif()

# coflow_px4_bridge against real PX4 SITL (../shared/px4-sitl, or $COFLOW_PX4_SITL): skipped
# with one line when the firmware is absent. One PX4 boot per release (each in a network and
# a /tmp of its own, so they may run side by side); label px4_sitl selects them
# (ctest -L px4_sitl).
if(TARGET coflow_px4_bridge)
  coflow_add_test(NAME px4_sitl_tests
    SOURCES px4_sitl_test.cpp px4_sitl.cpp
    LIBS coflow::px4_io coflow::px4_core coflow::config coflow::vehicle_model coflow::test_support nlohmann_json::nlohmann_json
    LABELS px4_sitl TIMEOUT 300)  # one label: gtest_discover_tests takes PROPERTIES as pairs
  target_compile_definitions(px4_sitl_tests PRIVATE COFLOW_PX4_SITL_DIR="${COFLOW_PX4_SITL_DIR}")
  add_dependencies(px4_sitl_tests coflow_px4_bridge)
endif()

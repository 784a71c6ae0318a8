# coflow_px4_io: PX4's side of the wire: the per-release wire types under PX4's type names, the
# PX4 topic table with each topic's type and QoS per side (the descriptors coflow::dds's
# endpoints take), conversions to and from the core's structs. Not a core (DDS).
add_library(coflow_px4_io src/topics.cpp src/qos.cpp src/convert.cpp)
add_library(coflow::px4_io ALIAS coflow_px4_io)
target_include_directories(coflow_px4_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_px4_io PUBLIC coflow::px4_core coflow::px4_msgs coflow::dds
                                    PRIVATE coflow::warnings)

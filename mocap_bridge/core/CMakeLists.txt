# coflow_mocap_core: NatNet 3.x/4.x decoder and encoder, frame conventions, exposure
# timing, body map and pose pipeline. Pure: no I/O, no clock, no allocation per frame.
add_library(coflow_mocap_core
  src/natnet_decoder.cpp
  src/natnet_encoder.cpp
  src/frame_convention.cpp
  src/timing.cpp
  src/body_map.cpp
  src/mocap_frame.cpp
  src/pose_pipeline.cpp
  src/natnet_emitter.cpp)
add_library(coflow::mocap_core ALIAS coflow_mocap_core)
target_include_directories(coflow_mocap_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(coflow_mocap_core PUBLIC Eigen3::Eigen PRIVATE coflow::warnings)

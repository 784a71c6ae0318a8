# sim/core: the pure dynamics + sensor-emulation library; sim/node: the coflow_sim process.
add_subdirectory(core)
if(COFLOW_WITH_DDS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt")
  add_subdirectory(node)
endif()

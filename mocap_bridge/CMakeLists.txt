# Motion-capture bridge: pure core (NatNet codec, frames, timing), I/O sources, and
# (later, by the lead) the DDS process in node/.
add_subdirectory(core)
add_subdirectory(io)
if(COFLOW_WITH_DDS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt")
  add_subdirectory(node)
endif()

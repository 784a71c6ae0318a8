# agent/: the manipulator agent. core/ is the pure library; node/ (the process) is added
# when it exists.
add_subdirectory(core)
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/node/CMakeLists.txt")
  add_subdirectory(node)
endif()

# One folder per component; each is added when it exists.
add_subdirectory(alloc)
# The link emulator of the multi-computer tests (needs libnetfilter-queue; Linux only).
add_subdirectory(support/netem)
foreach(dir runtime record planner agent hardware_bridge sim mocap_bridge tools nodes system interop security bench plot docs)
  if(NOT dir IN_LIST COFLOW_COMPONENTS AND NOT dir MATCHES "^(runtime|record|nodes|system|interop|security|bench|plot|docs)$")
    continue()
  endif()
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
# coflow view's core and its page in a browser (tools/view).
add_subdirectory(view)

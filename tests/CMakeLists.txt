# One folder per component; each is added when it exists.
foreach(dir runtime planner agent sim mocap_bridge system interop bench)
  if(NOT dir IN_LIST COFLOW_COMPONENTS AND NOT dir MATCHES "^(runtime|system|interop|bench)$")
    continue()
  endif()
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()

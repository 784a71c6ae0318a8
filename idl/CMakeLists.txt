# The wire contract. fastddsgen runs at build time for every .idl here; the generated
# code lives in the build tree only (never committed).
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

file(GLOB COFLOW_IDL_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.idl")
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/coflow/msg")
set(gen_sources "")
set(gen_outputs "")
foreach(idl ${COFLOW_IDL_FILES})
  get_filename_component(stem "${idl}" NAME_WE)
  list(APPEND gen_outputs "${gen_dir}/${stem}.h" "${gen_dir}/${stem}.cxx"
       "${gen_dir}/${stem}PubSubTypes.h" "${gen_dir}/${stem}PubSubTypes.cxx")
  list(APPEND gen_sources "${gen_dir}/${stem}.cxx" "${gen_dir}/${stem}PubSubTypes.cxx")
endforeach()
# One fastddsgen run for every file (a Java start-up costs about 4 s; each file then
# includes the others anyway). Its own temporary folder: fastddsgen preprocesses into
# <temp>/<file name>.cc (/tmp by default), which two builds at once would share.
set(tmp_dir "${gen_dir}/.fastddsgen")
add_custom_command(
  OUTPUT ${gen_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_dir}" "${tmp_dir}"
  COMMAND ${FASTDDSGEN} -replace -d "${gen_dir}" -t "${tmp_dir}" -I "${CMAKE_CURRENT_SOURCE_DIR}" ${COFLOW_IDL_FILES}
  DEPENDS ${COFLOW_IDL_FILES}
  COMMENT "fastddsgen coflow's IDL"
  VERBATIM)

add_library(coflow_msgs ${gen_sources})
add_library(coflow::msgs ALIAS coflow_msgs)
target_include_directories(coflow_msgs SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(coflow_msgs PUBLIC fastrtps fastcdr PRIVATE coflow::warnings_relaxed)
# Translation units of 6 generated files (two, for two cores): Fast DDS's and Fast CDR's
# headers, parsed once instead of once per file, were most of its compile time.
set_target_properties(coflow_msgs PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
set_property(GLOBAL PROPERTY COFLOW_IDL_FILES "${COFLOW_IDL_FILES}")

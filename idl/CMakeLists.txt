# The wire contract. fastddsgen runs at build time for every .idl here; the generated
# code lives in the build tree only (never committed).
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

file(GLOB COFLOW_IDL_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.idl")
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/coflow/msg")
set(gen_sources "")
foreach(idl ${COFLOW_IDL_FILES})
  get_filename_component(stem "${idl}" NAME_WE)
  set(outs "${gen_dir}/${stem}.h" "${gen_dir}/${stem}.cxx"
           "${gen_dir}/${stem}PubSubTypes.h" "${gen_dir}/${stem}PubSubTypes.cxx")
  # Its own temporary folder: fastddsgen preprocesses into <temp>/<file name>.cc (/tmp by
  # default), which two builds at once would share (idl/px4/CMakeLists.txt).
  set(tmp_dir "${gen_dir}/.fastddsgen_${stem}")
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_dir}" "${tmp_dir}"
    COMMAND ${FASTDDSGEN} -replace -d "${gen_dir}" -t "${tmp_dir}" -I "${CMAKE_CURRENT_SOURCE_DIR}" "${idl}"
    DEPENDS "${idl}" ${COFLOW_IDL_FILES}
    COMMENT "fastddsgen ${stem}.idl"
    VERBATIM)
  list(APPEND gen_sources "${gen_dir}/${stem}.cxx" "${gen_dir}/${stem}PubSubTypes.cxx")
endforeach()

add_library(coflow_msgs ${gen_sources})
add_library(coflow::msgs ALIAS coflow_msgs)
target_include_directories(coflow_msgs SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(coflow_msgs PUBLIC fastrtps fastcdr PRIVATE coflow::warnings_relaxed)
set_property(GLOBAL PROPERTY COFLOW_IDL_FILES "${COFLOW_IDL_FILES}")

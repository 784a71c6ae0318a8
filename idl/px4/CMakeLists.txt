# PX4's uORB wire types as PX4's uXRCE-DDS client registers them (px4_msgs::msg::dds_::<T>_),
# one folder per PX4 release that introduced a layout (1.14, 1.15, 1.16). Each folder's
# types live in their own outer module (px4_v1_14, ...), so that all releases link into one
# binary; hardware_bridge/px4/io sets the registered type name back to PX4's. fastddsgen runs
# at build time; the generated code stays in the build tree.
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(px4_gen_sources "")
set(px4_idl_files "")
foreach(release 1.14 1.15 1.16)
  string(REPLACE "." "_" tag "${release}")
  set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/px4_msgs/v${tag}")
  file(GLOB idls CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${release}/*.idl")
  set(outs "")
  foreach(idl ${idls})
    get_filename_component(stem "${idl}" NAME_WE)
    list(APPEND outs "${gen_dir}/${stem}.h" "${gen_dir}/${stem}.cxx"
         "${gen_dir}/${stem}PubSubTypes.h" "${gen_dir}/${stem}PubSubTypes.cxx")
    list(APPEND px4_gen_sources "${gen_dir}/${stem}.cxx" "${gen_dir}/${stem}PubSubTypes.cxx")
    list(APPEND px4_idl_files "${idl}")
  endforeach()
  # One fastddsgen run per release (a Java start-up costs about 4 s), with a temporary
  # folder of its own: fastddsgen preprocesses into <temp>/<file name>.cc, /tmp by default,
  # and the releases share file names (VehicleStatus.idl three times), so two runs at once
  # would read each other's (a type generated from another release's layout, or no
  # PubSubTypes at all: seen in a parallel build).
  set(tmp_dir "${gen_dir}/.fastddsgen")
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_dir}" "${tmp_dir}"
    COMMAND ${FASTDDSGEN} -replace -d "${gen_dir}" -t "${tmp_dir}" ${idls}
    DEPENDS ${idls}
    COMMENT "fastddsgen px4 ${release}"
    VERBATIM)
endforeach()

add_library(coflow_px4_msgs ${px4_gen_sources})
add_library(coflow::px4_msgs ALIAS coflow_px4_msgs)
target_include_directories(coflow_px4_msgs SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
target_link_libraries(coflow_px4_msgs PUBLIC fastrtps fastcdr PRIVATE coflow::warnings_relaxed)
# Translation units of 8 generated files (two cores stay busy): the Fast DDS and Fast CDR
# headers, parsed once instead of once per file, were most of its compile time. (Each
# release's types are in their own module, so the batches cannot clash.)
set_target_properties(coflow_px4_msgs PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
set_property(GLOBAL PROPERTY COFLOW_PX4_IDL_FILES "${px4_idl_files}")

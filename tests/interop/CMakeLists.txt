# Interoperability with another vendor: a Cyclone DDS subscriber built from the same IDL.
find_package(CycloneDDS QUIET)
find_program(CYCLONE_IDLC idlc)
if(NOT COFLOW_WITH_DDS OR NOT CycloneDDS_FOUND OR NOT CYCLONE_IDLC)
  message(STATUS "coflow: Cyclone DDS not found, interoperability test not built")
  return()
endif()
set(gen "${CMAKE_CURRENT_BINARY_DIR}/cyclone")
set(idl_dir "${PROJECT_SOURCE_DIR}/idl")
add_custom_command(
  OUTPUT "${gen}/common.c" "${gen}/common.h" "${gen}/sensing.c" "${gen}/sensing.h"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${gen}"
  COMMAND ${CYCLONE_IDLC} -x final -I "${idl_dir}" -o "${gen}" "${idl_dir}/common.idl"
  COMMAND ${CYCLONE_IDLC} -x final -I "${idl_dir}" -o "${gen}" "${idl_dir}/sensing.idl"
  DEPENDS "${idl_dir}/common.idl" "${idl_dir}/sensing.idl"
  COMMENT "Cyclone idlc sensing.idl")
add_executable(coflow_cyclone_subscriber cyclone_subscriber.c "${gen}/common.c" "${gen}/sensing.c")
target_include_directories(coflow_cyclone_subscriber PRIVATE "${gen}")
target_link_libraries(coflow_cyclone_subscriber PRIVATE CycloneDDS::ddsc)
coflow_add_test(NAME interop_tests SOURCES interop_test.cpp LIBS coflow::dds coflow::test_support TIMEOUT 120)
add_dependencies(interop_tests coflow_cyclone_subscriber)

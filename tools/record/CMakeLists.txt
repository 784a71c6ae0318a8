# coflow_record: `coflow record` and `coflow replay` on DDS, around the MCAP core
# (runtime/mcap): raw readers and writers of every coflow topic, the IDL as schemas.
if(COFLOW_WITH_DDS)
  # The IDL texts, embedded at configure time (re-run when a file changes).
  get_property(_idl_files GLOBAL PROPERTY COFLOW_IDL_FILES)
  set(COFLOW_IDL_ENTRIES "")
  foreach(idl ${_idl_files})
    get_filename_component(_name "${idl}" NAME)
    file(READ "${idl}" _text)
    string(APPEND COFLOW_IDL_ENTRIES "      {\"${_name}\", R\"coflow_idl(${_text})coflow_idl\"},\n")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${idl}")
  endforeach()
  configure_file(idl_files.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/idl_files.cpp" @ONLY)
  find_package(nlohmann_json REQUIRED)
  add_library(coflow_record recorder.cpp replayer.cpp schemas.cpp file_sink.cpp
                            "${CMAKE_CURRENT_BINARY_DIR}/idl_files.cpp")
  add_library(coflow::record ALIAS coflow_record)
  target_include_directories(coflow_record PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(coflow_record PUBLIC coflow::dds coflow::mcap nlohmann_json::nlohmann_json
                                      PRIVATE coflow::warnings)
endif()

coflow_add_test(NAME mocap_tests
  SOURCES
    natnet_decoder_test.cpp
    sample_client_test.cpp
    frame_convention_test.cpp
    encoder_test.cpp
    capture_test.cpp
    fuzz_test.cpp
    sources_test.cpp
    replay_pacer_test.cpp
  LIBS coflow::mocap_io coflow::mocap_core
  LABELS mocap)

# libFuzzer target for the NatNet decoder and capture reader: clang only, off the test
# path. Configure a separate build dir with
#   CXX=clang++ cmake ... -DCOFLOW_MOCAP_FUZZER=ON
option(COFLOW_MOCAP_FUZZER "Build the mocap libFuzzer target (clang)" OFF)
if(COFLOW_MOCAP_FUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "COFLOW_MOCAP_FUZZER needs clang (-fsanitize=fuzzer)")
  endif()
  # Instrument the libraries too, so that libFuzzer's coverage guidance sees the decoder.
  foreach(lib coflow_mocap_core coflow_mocap_io)
    target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined)
  endforeach()
  add_executable(fuzz_natnet fuzz_natnet.cpp)
  target_compile_options(fuzz_natnet PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_natnet PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_natnet PRIVATE coflow::mocap_io coflow::mocap_core coflow::warnings)
endif()

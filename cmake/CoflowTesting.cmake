# coflow_add_test(NAME name SOURCES a.cpp ... LIBS lib ... [LABELS l ...] [TIMEOUT s] [SERIAL])
# One gtest executable; every TEST becomes a ctest entry (discovered when ctest runs,
# so that building never executes a test binary). SERIAL: its tests run alone (wall-clock
# tests that measure real-time behaviour, which CPU-bound neighbours would distort).
function(coflow_add_test)
  cmake_parse_arguments(T "SERIAL" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main coflow::warnings)
  target_compile_definitions(${T_NAME} PRIVATE
    COFLOW_TESTDATA_DIR="${COFLOW_TESTDATA_DIR}"
    COFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COFLOW_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set(props TIMEOUT ${T_TIMEOUT})
  if(T_LABELS)
    list(APPEND props LABELS "${T_LABELS}")
  endif()
  if(T_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${T_NAME} DISCOVERY_MODE PRE_TEST PROPERTIES ${props})
endfunction()

# coflow_add_benchmark(NAME name SOURCES ... LIBS ...): off the test path.
function(coflow_add_benchmark)
  cmake_parse_arguments(B "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT COFLOW_BENCHMARKS)
    return()
  endif()
  add_executable(${B_NAME} ${B_SOURCES})
  target_link_libraries(${B_NAME} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main coflow::warnings)
endfunction()

coflow_add_test(NAME runtime_tests SOURCES config_test.cpp loop_timing_test.cpp
  LIBS coflow::config coflow::runtime)

if(COFLOW_WITH_DDS)
  add_library(coflow_test_support ../support/src/support.cpp)
  add_library(coflow::test_support ALIAS coflow_test_support)
  target_include_directories(coflow_test_support PUBLIC ../support/include)
  target_link_libraries(coflow_test_support PUBLIC GTest::gtest PRIVATE coflow::warnings)
  target_compile_definitions(coflow_test_support PRIVATE COFLOW_BINARY_DIR="${PROJECT_BINARY_DIR}")

  coflow_add_test(NAME dds_tests SOURCES dds_test.cpp
    LIBS coflow::dds coflow::test_support TIMEOUT 120)
endif()

coflow_add_test(NAME runtime_tests SOURCES config_test.cpp loop_timing_test.cpp peer_buffer_test.cpp
  child_process_test.cpp team_scenario_test.cpp run_layout_test.cpp
  LIBS coflow::config coflow::runtime)

if(COFLOW_WITH_DDS)
  add_library(coflow_test_support ../support/src/support.cpp)
  add_library(coflow::test_support ALIAS coflow_test_support)
  target_include_directories(coflow_test_support PUBLIC ../support/include)
  target_link_libraries(coflow_test_support PUBLIC GTest::gtest PRIVATE coflow::warnings)
  target_compile_definitions(coflow_test_support PRIVATE COFLOW_BINARY_DIR="${PROJECT_BINARY_DIR}")

  # Alone: they assert how soon a missed deadline and a lost writer are noticed.
  coflow_add_test(NAME dds_tests SOURCES dds_test.cpp topics_doc_test.cpp
    LIBS coflow::dds coflow::test_support TIMEOUT 120 SERIAL)
endif()

if(COFLOW_WITH_DDS)
  find_package(CLI11 REQUIRED)
  add_executable(coflow_lockstep_node lockstep_node.cpp)
  target_link_libraries(coflow_lockstep_node PRIVATE coflow::node CLI11::CLI11 coflow::warnings)
  # Alone: it asserts how soon a killed peer is noticed.
  coflow_add_test(NAME multiprocess_tests SOURCES multiprocess_test.cpp
    LIBS coflow::test_support TIMEOUT 180 SERIAL)
  add_dependencies(multiprocess_tests coflow_lockstep_node)
endif()

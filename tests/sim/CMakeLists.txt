coflow_add_test(NAME sim_tests
  SOURCES
    test_hover.cpp
  LIBS coflow::sim_core)

coflow_add_test(NAME planner_tests
  SOURCES
    test_activation.cpp
    test_flow_field.cpp
    test_planner.cpp
    test_properties.cpp
  LIBS coflow::planner_core)

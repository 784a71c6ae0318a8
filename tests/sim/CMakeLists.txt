coflow_add_test(NAME sim_tests
  SOURCES
    test_conservation.cpp
    test_grasp.cpp
    test_hover.cpp
    test_model.cpp
    test_sensors.cpp
  LIBS coflow::sim_core)

coflow_add_test(NAME agent_tests
  SOURCES
    mixer_test.cpp
    kinematics_test.cpp
    formation_test.cpp
    dynamics_test.cpp
    controller_test.cpp
    agent_core_test.cpp
    malloc_counter.cpp
  LIBS coflow::agent_core)

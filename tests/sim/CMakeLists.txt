coflow_add_test(NAME sim_tests
  SOURCES
    conservation_test.cpp
    grasp_test.cpp
    hover_test.cpp
    model_test.cpp
    position_hold_test.cpp
    sensors_test.cpp
    team_test.cpp
  LIBS coflow::sim_core)

# Separate binary: it interposes malloc to count allocations.
coflow_add_test(NAME sim_alloc_tests
  SOURCES no_alloc_test.cpp
  LIBS coflow::sim_core coflow::malloc_counter)

# RunMetrics (sim/metrics); its library is defined with the sim process (DDS builds).
if(TARGET coflow::run_metrics)
  coflow_add_test(NAME run_metrics_tests
    SOURCES run_metrics_test.cpp
    LIBS coflow::run_metrics)
endif()

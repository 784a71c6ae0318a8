coflow_add_test(NAME agent_tests
  SOURCES
    mixer_test.cpp
    kinematics_test.cpp
    formation_test.cpp
    carry_forward_test.cpp
    dynamics_test.cpp
    controller_test.cpp
    agent_core_test.cpp
    failsafe_test.cpp
  LIBS coflow::agent_core coflow::malloc_counter)

# Agreement of the agent's decentralized model with the simulator's coupled truth
# (only when sim/core is part of the build).
if(TARGET coflow::sim_core)
  coflow_add_test(NAME agent_sim_tests
    SOURCES sim_agreement_test.cpp
    LIBS coflow::agent_core coflow::sim_core)
endif()

# Teams flown in-process (planner, agents, simulator cores; no DDS): where the internal
# force comes from.
if(TARGET coflow::sim_core AND TARGET coflow::planner_core)
  coflow_add_test(NAME team_flight_tests
    SOURCES team_flight_test.cpp
    LIBS coflow::agent_core coflow::sim_core coflow::planner_core)
endif()

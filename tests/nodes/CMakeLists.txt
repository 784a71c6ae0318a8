# The processes' adapters and the policy moved out of their loops (pure).
if(NOT COFLOW_WITH_DDS OR NOT TARGET coflow::agent_node OR NOT TARGET coflow::planner_node OR NOT TARGET coflow::sim_node
   OR NOT TARGET coflow::mocap_node)
  return()
endif()
coflow_add_test(NAME nodes_tests SOURCES adapters_test.cpp policies_test.cpp agent_settings_test.cpp
  LIBS coflow::agent_node coflow::planner_node coflow::sim_node coflow::mocap_node)
if(TARGET coflow::scenario_check)
  coflow_add_test(NAME scenario_check_tests SOURCES scenario_check_test.cpp LIBS coflow::scenario_check coflow::config)
endif()

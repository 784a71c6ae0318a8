# coflow record and replay: the MCAP core alone (tests/record/mcap_test.cpp).
coflow_add_test(NAME mcap_tests SOURCES mcap_test.cpp LIBS coflow::mcap)
# End to end with the reference reader (node, tests/record/js): a lockstep flight recorded,
# then replayed into two more recordings (zstd, lz4).
if(TARGET coflow AND TARGET coflow_sim AND TARGET coflow_planner AND TARGET coflow_agent)
  add_test(NAME record.flight_and_replay
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/record_test.sh" "${PROJECT_BINARY_DIR}"
                   "${PROJECT_SOURCE_DIR}")
  set_tests_properties(record.flight_and_replay PROPERTIES LABELS system TIMEOUT 600)
  # Issue #28: the planner fed a recording reproduces the recorded setpoints bit for bit.
  add_test(NAME record.planner_reproduces_setpoints
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/planner_replay_test.sh" "${PROJECT_BINARY_DIR}"
                   "${PROJECT_SOURCE_DIR}")
  set_tests_properties(record.planner_reproduces_setpoints PROPERTIES LABELS system TIMEOUT 600)
endif()

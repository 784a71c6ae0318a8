# The supervisor's judging rules over a fake backend, and the team inventory against a
# flight's layout (the real backends are covered by tests/system: coflow run, coflow launch).
if(NOT TARGET coflow_flight)
  return()
endif()
coflow_add_test(NAME tools_tests SOURCES supervisor_test.cpp team_test.cpp LIBS coflow::flight)

# The coflow command's own pieces: the supervisor's judging rules over a fake backend, the
# team inventory against a flight's layout (the real backends are covered by tests/system:
# coflow run, coflow launch), and the lines `coflow demo` ends with.
if(TARGET coflow_flight AND TARGET coflow::demo_summary)
  coflow_add_test(NAME tools_tests SOURCES supervisor_test.cpp team_test.cpp demo_summary_test.cpp
    LIBS coflow::flight coflow::demo_summary)
endif()
# Slower (a package, an install, a configure and build of the example): label `package`,
# so that `ctest -L package` picks them and `ctest -LE package` leaves them out.
if(TARGET coflow AND TARGET coflow_planner_core)
  add_test(NAME package.deb
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh" "${PROJECT_BINARY_DIR}")
  add_test(NAME package.find_package_example
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/example_test.sh" "${PROJECT_BINARY_DIR}"
                   "${PROJECT_SOURCE_DIR}/examples/plan_path")
  set_tests_properties(package.deb package.find_package_example PROPERTIES LABELS package TIMEOUT 600)
endif()

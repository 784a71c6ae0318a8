# The coflow command's own pieces, and what it ships: the .deb and the CMake package.
if(TARGET coflow::demo_summary)
  coflow_add_test(NAME tools_tests SOURCES demo_summary_test.cpp LIBS coflow::demo_summary)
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

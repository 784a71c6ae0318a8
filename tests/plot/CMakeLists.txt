# The plotting scripts' legends cover no data (tools/plot/coflow_legend.py), on plans of the
# shipped scenarios and a lockstep run (inside the test's network namespace).
if(NOT TARGET coflow OR NOT TARGET coflow_planner_offline)
  return()
endif()
add_test(NAME plot_legend_tests
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_legend_test.py
                 --coflow $<TARGET_FILE:coflow>
                 --tools ${PROJECT_BINARY_DIR}/share/coflow/tools
                 --source ${PROJECT_SOURCE_DIR})
set_tests_properties(plot_legend_tests PROPERTIES TIMEOUT 300 LABELS "plot")

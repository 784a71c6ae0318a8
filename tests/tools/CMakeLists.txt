# The coflow command's own pieces.
if(TARGET coflow::demo_summary)
  coflow_add_test(NAME tools_tests SOURCES demo_summary_test.cpp LIBS coflow::demo_summary)
endif()


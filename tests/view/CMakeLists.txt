# coflow view (docs/view.md): the core alone, and the page in headless Chromium.
if(NOT TARGET coflow_view_core)
  return()
endif()
coflow_add_test(NAME view_core_tests SOURCES view_core_test.cpp LIBS coflow::view_core)

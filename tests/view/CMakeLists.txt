# coflow view (docs/view.md): the core alone, and the page in headless Chromium.
if(NOT TARGET coflow_view_core)
  return()
endif()
coflow_add_test(NAME view_core_tests SOURCES view_core_test.cpp LIBS coflow::view_core)
# The page in Debian's headless Chromium during a lockstep flight; its screenshots, DOM text
# and latency figures are kept in the build folder (tests/view/artifacts).
if(TARGET coflow AND TARGET coflow_sim AND TARGET coflow_planner AND TARGET coflow_agent)
  add_test(NAME view.page_in_chromium
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh" "${PROJECT_BINARY_DIR}"
                   "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/artifacts")
  set_tests_properties(view.page_in_chromium PROPERTIES LABELS system TIMEOUT 400)
  # The same with DDS Security: the view as the operator identity.
  add_test(NAME view.page_in_chromium_secure
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/view_test.sh" "${PROJECT_BINARY_DIR}"
                   "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/artifacts_secure" secure)
  set_tests_properties(view.page_in_chromium_secure PROPERTIES LABELS system TIMEOUT 400)
endif()

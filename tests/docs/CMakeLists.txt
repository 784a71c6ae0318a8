# The documentation's links, figures and repository paths resolve (docs/ and README.md).
add_test(NAME docs_link_tests COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_links.py
                                      ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_link_tests PROPERTIES LABELS "docs")

# cmake -DIN=page.html -DOUT=page.cpp -P embed_page.cmake: the page as a C++ string
# (coflow::view::kPageHtml), so that coflow serves it with no file beside it.
file(READ "${IN}" text)
string(FIND "${text}" ")coflow_page\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} holds the raw string's delimiter")
endif()
file(WRITE "${OUT}.tmp" "// Generated from tools/view/page/index.html by embed_page.cmake.\n"
  "#include \"coflow/view/server.hpp\"\n"
  "const char* const coflow::view::kPageHtml = R\"coflow_page(${text})coflow_page\";\n")
file(RENAME "${OUT}.tmp" "${OUT}")

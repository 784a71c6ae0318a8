# coflow view (docs/view.md): the web page of a flying team.
find_package(OpenSSL REQUIRED)
find_package(nlohmann_json REQUIRED)
# The pure part: HTTP requests, the WebSocket handshake and frames, the view state and its
# JSON, the page's commands (unit tests in tests/view).
add_library(coflow_view_core STATIC core/src/http.cpp core/src/websocket.cpp core/src/view_state.cpp
            core/src/foxglove.cpp)
add_library(coflow::view_core ALIAS coflow_view_core)
target_include_directories(coflow_view_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
target_link_libraries(coflow_view_core PUBLIC nlohmann_json::nlohmann_json
                      PRIVATE OpenSSL::Crypto coflow::scenario coflow::warnings)
# The page, embedded at build time (an edit of index.html rebuilds only this file).
set(_page_cpp "${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp")
add_custom_command(OUTPUT "${_page_cpp}"
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/page/index.html -DOUT=${_page_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS page/index.html embed_page.cmake COMMENT "tools/view/page/index.html")
# The process side: DDS feed, poll() server (linked into `coflow`).
add_library(coflow_view STATIC src/server.cpp src/feed.cpp "${_page_cpp}")
add_library(coflow::view ALIAS coflow_view)
target_include_directories(coflow_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(coflow_view PUBLIC coflow::dds coflow::view_core
                      PRIVATE coflow::config coflow::runtime coflow::warnings)

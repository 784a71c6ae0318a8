# coflow::malloc_counter: the allocation counter the core tests share.
# The counter interposes malloc, which the sanitizers own: a stub there.
if(COFLOW_SANITIZE)
  add_library(coflow_malloc_counter STATIC malloc_counter_stub.cpp)
else()
  add_library(coflow_malloc_counter STATIC malloc_counter.cpp)
endif()
add_library(coflow::malloc_counter ALIAS coflow_malloc_counter)
target_include_directories(coflow_malloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(coflow_malloc_counter PRIVATE coflow::warnings)

# Warnings for coflow's own code. Generated fastddsgen code links coflow::warnings_relaxed.
# -Wnull-dereference is left out: GCC 12 at -O2 reports it inside nlohmann::json and Eigen
# (system headers, inlined), where no null pointer exists.
add_library(coflow_warnings INTERFACE)
add_library(coflow::warnings ALIAS coflow_warnings)
target_compile_options(coflow_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  -Wcast-align -Wunused -Woverloaded-virtual -Wdouble-promotion
  -Wformat=2 -Werror>)

# fastddsgen 2.3.0 output trips -Wold-style-cast and -Wsign-conversion (fastdds-notes.md);
# only those are relaxed, and only on the generated library.
add_library(coflow_warnings_relaxed INTERFACE)
add_library(coflow::warnings_relaxed ALIAS coflow_warnings_relaxed)
target_compile_options(coflow_warnings_relaxed INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wno-old-style-cast -Wno-sign-conversion -Werror)

if(COFLOW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

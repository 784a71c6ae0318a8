# The link emulator of the multi-computer tests (docs/deployment.md, "Wi-Fi"): a seeded
# model of loss, delay and reordering (pure), and coflow_netem, which applies it to the
# packets of a network namespace through the kernel's NFQUEUE (libnetfilter-queue).
add_library(coflow_netem_core src/impairment.cpp)
add_library(coflow::netem_core ALIAS coflow_netem_core)
target_include_directories(coflow_netem_core PUBLIC include)
target_link_libraries(coflow_netem_core PRIVATE coflow::warnings)

find_package(PkgConfig REQUIRED)
pkg_check_modules(NETFILTER_QUEUE REQUIRED IMPORTED_TARGET libnetfilter_queue)
add_executable(coflow_netem netem_main.cpp)
target_link_libraries(coflow_netem PRIVATE coflow::netem_core PkgConfig::NETFILTER_QUEUE coflow::warnings)

coflow_add_test(NAME netem_tests SOURCES impairment_test.cpp LIBS coflow::netem_core)

# The harness of the multi-computer tests: namespaces on a bridge, sshd per computer, the
# links' emulators and counters (needs coflow::test_support, made with the DDS tests).
if(COFLOW_WITH_DDS)
  find_package(nlohmann_json REQUIRED)
  add_library(coflow_net_team src/net_team.cpp src/team_flight.cpp)
  add_library(coflow::net_team ALIAS coflow_net_team)
  target_include_directories(coflow_net_team PUBLIC include)
  target_link_libraries(coflow_net_team PUBLIC coflow::netem_core coflow::test_support
    nlohmann_json::nlohmann_json PRIVATE coflow::warnings)
  target_compile_definitions(coflow_net_team PRIVATE COFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(coflow_net_team coflow_netem)
endif()

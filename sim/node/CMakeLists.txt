# coflow_sim: the simulator process (DDS) around sim/core.
find_package(nlohmann_json REQUIRED)
add_library(coflow_run_metrics ../metrics/src/run_metrics.cpp)
add_library(coflow::run_metrics ALIAS coflow_run_metrics)
target_include_directories(coflow_run_metrics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/../metrics/include>)
target_link_libraries(coflow_run_metrics PUBLIC coflow::scenario PRIVATE coflow::warnings)

add_executable(coflow_sim main.cpp sim_node.cpp adapter.cpp sim_settings.cpp)
target_link_libraries(coflow_sim PRIVATE coflow::sim_core coflow::run_metrics coflow::node coflow::mocap_io
                                         nlohmann_json::nlohmann_json coflow::warnings)
install(TARGETS coflow_sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

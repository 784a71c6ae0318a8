# The `coflow` command for people.
if(COFLOW_WITH_DDS)
  # The team inventory reader (deploy/teams/*.yaml): `coflow launch` and `coflow security
  # init --team` read a team file the same way.
  add_library(coflow_team coflow/team.cpp)
  add_library(coflow::team ALIAS coflow_team)
  target_include_directories(coflow_team PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/coflow>)
  target_link_libraries(coflow_team PUBLIC coflow::config PRIVATE coflow::warnings)
  add_subdirectory(security)
  add_subdirectory(record)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json REQUIRED)
  # The lines `coflow demo` ends with (pure formatting, unit-tested in tests/tools).
  add_library(coflow_demo_summary coflow/demo_summary.cpp)
  add_library(coflow::demo_summary ALIAS coflow_demo_summary)
  target_include_directories(coflow_demo_summary PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/coflow)
  target_link_libraries(coflow_demo_summary PUBLIC nlohmann_json::nlohmann_json PRIVATE coflow::warnings)
  # The one supervisor of a flight's processes and the team inventory (pure: no DDS, no
  # clock of its own), with unit tests of their rules (tests/tools).
  # The flight pipeline's supervisor and its local backend (the ssh one is launch's).
  add_library(coflow_flight STATIC coflow/flight/supervisor.cpp coflow/launcher.cpp)
  add_library(coflow::flight ALIAS coflow_flight)
  target_include_directories(coflow_flight PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/coflow)
  target_link_libraries(coflow_flight PUBLIC coflow::team coflow::config coflow::runtime
                        PRIVATE coflow::warnings)
  target_compile_definitions(coflow_flight PRIVATE COFLOW_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_executable(coflow coflow/main.cpp coflow/commands.cpp coflow/run_cmd.cpp coflow/topic_cmd.cpp
                        coflow/msg_text.cpp coflow/out_dir.cpp coflow/run_registry.cpp
                        coflow/summaries.cpp coflow/launch_cmd.cpp coflow/remote_cmd.cpp
                        coflow/latency_cmd.cpp coflow/record_cmd.cpp coflow/sha256.cpp coflow/flight/processes.cpp
                        coflow/gettid_cache.cpp
                        coflow/launch/ssh.cpp coflow/launch/session.cpp coflow/launch/plan.cpp
                        coflow/launch/preflight.cpp coflow/launch/ssh_backend.cpp coflow/launch/units.cpp)
  target_include_directories(coflow PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/coflow)
  target_link_libraries(coflow PRIVATE coflow::flight coflow::dds coflow::runtime coflow::config coflow::node
                                       CLI11::CLI11 coflow::security_tool coflow::version coflow::demo_summary coflow::record
                                       coflow::warnings)
  find_package(OpenSSL REQUIRED)
  target_link_libraries(coflow PRIVATE OpenSSL::Crypto)  # sha256 of the files coflow launch copies
  find_package(nlohmann_json REQUIRED)
  target_link_libraries(coflow PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(coflow PRIVATE COFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            COFLOW_BINARY_DIR="${PROJECT_BINARY_DIR}")
  if(TARGET coflow_planner_offline)
    target_link_libraries(coflow PRIVATE coflow_planner_offline)
    target_link_libraries(coflow PRIVATE coflow_planner_compare)
    target_sources(coflow PRIVATE coflow/compare_cmd.cpp)
    target_compile_definitions(coflow PRIVATE COFLOW_HAVE_PLANNER=1)
  endif()
  if(TARGET coflow_mocap_io)
    target_link_libraries(coflow PRIVATE coflow_mocap_io)
    target_compile_definitions(coflow PRIVATE COFLOW_HAVE_MOCAP=1)
  endif()
  install(TARGETS coflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The plotting scripts, installed with the tools and found relative to the executable
# (runtime::find_tool_file): <prefix>/share/coflow/tools, mirrored in the build tree so
# that a build runs the same way as an install, never from the source tree.
file(GLOB COFLOW_PLOT_SCRIPTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/plot/*.py")
set(_plot_copies "")
foreach(script ${COFLOW_PLOT_SCRIPTS})
  get_filename_component(_name "${script}" NAME)
  set(_dest "${PROJECT_BINARY_DIR}/share/coflow/tools/${_name}")
  add_custom_command(OUTPUT "${_dest}" COMMAND ${CMAKE_COMMAND} -E copy "${script}" "${_dest}"
                     DEPENDS "${script}" COMMENT "tools/plot/${_name}")
  list(APPEND _plot_copies "${_dest}")
endforeach()
add_custom_target(coflow_tool_files ALL DEPENDS ${_plot_copies})
install(FILES ${COFLOW_PLOT_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/coflow/tools)

# The one strict check of a scenario file (coflow plan, run and check).
if(COFLOW_WITH_DDS AND TARGET coflow::agent_settings AND TARGET coflow::sim_settings AND TARGET coflow::mocap_settings
   AND TARGET coflow_planner_offline AND TARGET coflow::px4_settings)
  add_library(coflow_scenario_check check/scenario_check.cpp)
  add_library(coflow::scenario_check ALIAS coflow_scenario_check)
  target_include_directories(coflow_scenario_check PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/check)
  target_link_libraries(coflow_scenario_check PUBLIC coflow::config
    PRIVATE coflow::agent_settings coflow::sim_settings coflow::mocap_settings coflow::px4_settings
            coflow_planner_offline coflow::warnings)
  target_link_libraries(coflow PRIVATE coflow::scenario_check)
endif()

# `coflow view`: the web page of a flying team (tools/view, docs/view.md).
if(COFLOW_WITH_DDS)
  add_subdirectory(view)
  target_link_libraries(coflow PRIVATE coflow::view)
endif()

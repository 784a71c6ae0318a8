cmake_minimum_required(VERSION 3.22)
project(coflow VERSION 0.1.0 LANGUAGES C CXX)

# Options ------------------------------------------------------------------
option(COFLOW_WITH_DDS "Build the DDS runtime, the IDL types and the processes" ON)
option(COFLOW_BENCHMARKS "Build the Google Benchmark targets (off the test path)" OFF)
option(BUILD_TESTING "Build the tests" ON)
option(COFLOW_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
# Debug information of a RelWithDebInfo build: "lines" (-g1: file, line and function in
# every backtrace and core) halves the compile time of the Eigen-heavy cores against "full"
# (-g: variables and types for a debugger too). Measured in docs/conventions.md.
set(COFLOW_DEBUG_INFO "lines" CACHE STRING "RelWithDebInfo debug information: lines or full")
set_property(CACHE COFLOW_DEBUG_INFO PROPERTY STRINGS lines full)
if(NOT COFLOW_DEBUG_INFO MATCHES "^(lines|full)$")
  message(FATAL_ERROR "COFLOW_DEBUG_INFO must be lines or full, not '${COFLOW_DEBUG_INFO}'")
endif()
if(COFLOW_DEBUG_INFO STREQUAL "lines")
  # After CMake's own -g in the flags: GCC takes the last level given.
  add_compile_options("$<$<CONFIG:RelWithDebInfo>:-g1>")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(CoflowWarnings)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

if(BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
include(CoflowTesting)
if(COFLOW_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Where the shipped DDS profiles and scenarios live, so that processes find them
# without any environment variable (build tree first, then the install prefix).
set(COFLOW_SOURCE_DEPLOY_DIR "${CMAKE_CURRENT_SOURCE_DIR}/deploy")
set(COFLOW_INSTALL_DEPLOY_DIR "${CMAKE_INSTALL_FULL_DATADIR}/coflow")
# The shared data sits beside the checkout (../shared/testdata); a worktree one folder deeper
# finds it one level up. Under CI (.ci/run) a test that needs it fails when it is absent.
set(_testdata "${CMAKE_CURRENT_SOURCE_DIR}/../shared/testdata")
foreach(_up "../.." "../../..")
  if(NOT EXISTS "${_testdata}" AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_up}/shared/testdata")
    get_filename_component(_testdata "${CMAKE_CURRENT_SOURCE_DIR}/${_up}/shared/testdata" ABSOLUTE)
  endif()
endforeach()
# A clone elsewhere (CI's fresh checkout in a temporary folder) finds it beside the
# repository it was cloned from.
if(NOT EXISTS "${_testdata}")
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${CMAKE_CURRENT_SOURCE_DIR}" config --get remote.origin.url
                    OUTPUT_VARIABLE _origin OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(_origin AND IS_DIRECTORY "${_origin}" AND EXISTS "${_origin}/../shared/testdata")
      get_filename_component(_testdata "${_origin}/../shared/testdata" ABSOLUTE)
    endif()
  endif()
endif()
set(COFLOW_TESTDATA_DIR "${_testdata}" CACHE PATH
    "Recorded data shared between projects (read in place, never copied)")
# Real PX4 SITL builds (../shared/px4-sitl/README.md), found the same way; tests take
# $COFLOW_PX4_SITL first and skip with one line when neither exists.
set(_px4_sitl "${CMAKE_CURRENT_SOURCE_DIR}/../shared/px4-sitl")
foreach(_up "../.." "../../..")
  if(NOT EXISTS "${_px4_sitl}" AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_up}/shared/px4-sitl")
    get_filename_component(_px4_sitl "${CMAKE_CURRENT_SOURCE_DIR}/${_up}/shared/px4-sitl" ABSOLUTE)
  endif()
endforeach()
if(NOT EXISTS "${_px4_sitl}")
  find_package(Git QUIET)
  if(GIT_FOUND)
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${CMAKE_CURRENT_SOURCE_DIR}" config --get remote.origin.url
                    OUTPUT_VARIABLE _origin OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(_origin AND IS_DIRECTORY "${_origin}" AND EXISTS "${_origin}/../shared/px4-sitl")
      get_filename_component(_px4_sitl "${_origin}/../shared/px4-sitl" ABSOLUTE)
    endif()
  endif()
endif()
set(COFLOW_PX4_SITL_DIR "${_px4_sitl}" CACHE PATH
    "PX4 SITL builds and the Micro XRCE-DDS Agent for tests ($COFLOW_PX4_SITL overrides)")

# Components: cores are pure libraries; node/ folders hold the processes.
add_subdirectory(runtime)
if(COFLOW_WITH_DDS)
  add_subdirectory(idl)
endif()
# COFLOW_COMPONENTS limits which components are built (a developer's partial build).
# hardware_bridge comes before sim: the PX4 stand-in (sim/px4_standin) uses its PX4 core.
set(COFLOW_COMPONENTS "planner;agent;hardware_bridge;sim;mocap_bridge;tools" CACHE STRING
    "Components to build")
foreach(component ${COFLOW_COMPONENTS})
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt")
    add_subdirectory(${component})
  endif()
endforeach()
if(BUILD_TESTING OR COFLOW_BENCHMARKS)
  add_subdirectory(tests)
endif()

# coflow_demo: what the demo flight starts (`coflow demo`: the planner, the agents and the
# simulator on the lockstep clock) and the plot scripts, nothing else: deploy/demo.sh builds
# this, deploy/test.sh everything. The bridges (mocap, PX4, arm) are built by the full build;
# a run that needs one that is not built says which (tools/coflow/launcher.cpp).
add_custom_target(coflow_demo)
foreach(t coflow coflow_planner coflow_agent coflow_sim coflow_tool_files)
  if(TARGET ${t})
    add_dependencies(coflow_demo ${t})
  endif()
endforeach()

include(CoflowInstall)

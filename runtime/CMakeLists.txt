# coflow_geometry: rotation helpers shared by the cores (header-only, pure).
add_library(coflow_geometry INTERFACE)
add_library(coflow::geometry ALIAS coflow_geometry)
target_include_directories(coflow_geometry INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/geometry/include>)
target_link_libraries(coflow_geometry INTERFACE Eigen3::Eigen)

# coflow_scenario: pure scenario data and validation (cores may link it).
add_library(coflow_scenario scenario/src/scenario.cpp)
add_library(coflow::scenario ALIAS coflow_scenario)
target_include_directories(coflow_scenario PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/scenario/include>)
target_link_libraries(coflow_scenario PUBLIC Eigen3::Eigen PRIVATE coflow::warnings)

# coflow_vehicle_model: coflow's rotor model, the rotors and the mixer (allocation, limits,
# saturation priority), below the agent core and the PX4 core that both use it (pure).
add_library(coflow_vehicle_model vehicle/src/rotors.cpp vehicle/src/mixer.cpp)
add_library(coflow::vehicle_model ALIAS coflow_vehicle_model)
target_include_directories(coflow_vehicle_model PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/vehicle/include>)
target_link_libraries(coflow_vehicle_model PUBLIC Eigen3::Eigen coflow::scenario PRIVATE coflow::warnings)

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/config/src/yaml_node.cpp")
  find_package(yaml-cpp REQUIRED)
  # coflow_config: YAML files -> validated structs, one-line errors (file I/O: not a core).
  add_library(coflow_config config/src/yaml_node.cpp config/src/scenario_loader.cpp config/src/run_settings.cpp
    config/src/run_layout.cpp)
  add_library(coflow::config ALIAS coflow_config)
  target_include_directories(coflow_config PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/config/include>)
  target_link_libraries(coflow_config PUBLIC coflow::scenario PRIVATE yaml-cpp coflow::warnings)
endif()

# coflow_runtime: what every process uses besides DDS (clock, loop timing, lockstep
# bookkeeping, logging, signals, CSV recorder).
find_package(spdlog REQUIRED)
add_library(coflow_runtime process/src/clock.cpp process/src/loop_timing.cpp
  process/src/lockstep.cpp process/src/process.cpp process/src/csv_recorder.cpp
  process/src/child_process.cpp)
add_library(coflow::runtime ALIAS coflow_runtime)
target_include_directories(coflow_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/process/include>)
target_link_libraries(coflow_runtime PUBLIC spdlog::spdlog Threads::Threads PRIVATE coflow::warnings)

if(COFLOW_WITH_DDS)
  # coflow_dds: participant from a loopback-only profile, topic table, QoS, endpoints.
  find_package(OpenSSL REQUIRED)
  find_package(tinyxml2 REQUIRED)
  add_library(coflow_dds dds/src/participant.cpp dds/src/qos.cpp dds/src/validate.cpp
                         dds/src/endpoints.cpp dds/src/log_drops.cpp dds/src/security.cpp)
  add_library(coflow::dds ALIAS coflow_dds)
  target_include_directories(coflow_dds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/dds/include>)
  # libcrypto and tinyxml2 (both already Fast DDS's dependencies) check the DDS Security
  # files before Fast DDS sees them (security.cpp).
  target_link_libraries(coflow_dds PUBLIC coflow::msgs coflow::runtime Eigen3::Eigen Threads::Threads
                                   PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2 coflow::scenario coflow::warnings)
  target_compile_definitions(coflow_dds PRIVATE
    COFLOW_SOURCE_DEPLOY_DIR="${COFLOW_SOURCE_DEPLOY_DIR}"
    COFLOW_INSTALL_DEPLOY_DIR="${COFLOW_INSTALL_DEPLOY_DIR}")
endif()

# coflow_version: the version and a hash of the wire contract (every idl/ file), so that
# `coflow launch` can refuse a team whose computers would not understand each other. The
# hash is taken at configure time; a changed .idl re-runs the configure step.
file(GLOB_RECURSE COFLOW_IDL_FILES "${PROJECT_SOURCE_DIR}/idl/*.idl")
list(SORT COFLOW_IDL_FILES)
set(_idl_text "")
foreach(f ${COFLOW_IDL_FILES})
  file(RELATIVE_PATH _rel "${PROJECT_SOURCE_DIR}" "${f}")
  file(READ "${f}" _content)
  string(APPEND _idl_text "${_rel}\n${_content}\n")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${COFLOW_IDL_FILES})
string(SHA256 COFLOW_IDL_SHA256 "${_idl_text}")
string(SUBSTRING "${COFLOW_IDL_SHA256}" 0 16 COFLOW_IDL_HASH)
configure_file(process/version.hpp.in "${PROJECT_BINARY_DIR}/generated/coflow/version.hpp" @ONLY)
add_library(coflow_version INTERFACE)
add_library(coflow::version ALIAS coflow_version)
target_include_directories(coflow_version INTERFACE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)

if(COFLOW_WITH_DDS)
  # coflow_node: the common start of every process (options, logging, scenario, DDS).
  find_package(CLI11 REQUIRED)
  add_library(coflow_node node/src/context.cpp node/src/main.cpp node/src/ticks.cpp node/src/tick_source.cpp)
  add_library(coflow::node ALIAS coflow_node)
  target_include_directories(coflow_node PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/node/include>)
  find_package(nlohmann_json REQUIRED)
  target_link_libraries(coflow_node PUBLIC coflow::dds coflow::config coflow::runtime nlohmann_json::nlohmann_json
                                    PRIVATE CLI11::CLI11 coflow::version coflow::warnings)
endif()

# coflow_mcap: the MCAP writer and reader (pure) of `coflow record` and `coflow replay`.
add_subdirectory(mcap)

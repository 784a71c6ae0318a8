# What `cmake --install` and `cpack -G DEB` ship, in one place (included last by the top
# CMakeLists.txt, once every target exists):
# - the processes and `coflow` (their own install() lines), the plot scripts, the DDS
#   profiles, scenarios, team files and systemd units under share/coflow, the docs under
#   share/doc/coflow;
# - the pure cores as a CMake package: find_package(coflow CONFIG) gives coflow::planner_core,
#   coflow::agent_core, coflow::sim_core, coflow::mocap_core and what they link
#   (coflow::scenario, coflow::geometry, coflow::vehicle_model), headers under include/coflow/.
include(CMakePackageConfigHelpers)

set(COFLOW_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/coflow")

# Shared files: a process finds them at <its prefix>/share/coflow (dds::deploy_dir()).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/deploy/profiles" "${PROJECT_SOURCE_DIR}/deploy/scenarios"
                  "${PROJECT_SOURCE_DIR}/deploy/teams" "${PROJECT_SOURCE_DIR}/deploy/systemd"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/coflow")
install(FILES "${PROJECT_SOURCE_DIR}/README.md" DESTINATION "${CMAKE_INSTALL_DOCDIR}")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION "${CMAKE_INSTALL_DOCDIR}/docs")

# The library package. The cores are static, so a consumer links their objects; their
# private links (the warnings flags, the header-only geometry) appear as link-only
# entries, hence coflow_warnings in the set (its flags never reach a consumer).
set(_coflow_exported coflow_scenario coflow_geometry coflow_vehicle_model coflow_planner_core coflow_agent_core
                     coflow_sim_core coflow_mocap_core coflow_warnings)
set(_coflow_export_ok TRUE)
foreach(_t ${_coflow_exported})
  if(NOT TARGET ${_t})
    set(_coflow_export_ok FALSE)  # a partial build (COFLOW_COMPONENTS) exports nothing, not half
  endif()
endforeach()
if(_coflow_export_ok)
  foreach(_t ${_coflow_exported})
    string(REGEX REPLACE "^coflow_" "" _short "${_t}")
    set_target_properties(${_t} PROPERTIES EXPORT_NAME ${_short})
  endforeach()
  install(TARGETS ${_coflow_exported} EXPORT coflowTargets
          ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
          INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  foreach(_dir runtime/scenario runtime/geometry runtime/vehicle planner/core agent/core sim/core mocap_bridge/core)
    install(DIRECTORY "${PROJECT_SOURCE_DIR}/${_dir}/include/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  endforeach()
  install(EXPORT coflowTargets NAMESPACE coflow:: DESTINATION "${COFLOW_CMAKE_DIR}")
  configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/coflowConfig.cmake.in"
                                "${PROJECT_BINARY_DIR}/coflowConfig.cmake"
                                INSTALL_DESTINATION "${COFLOW_CMAKE_DIR}")
  # 0.x: a minor release may change the API, so only the same minor is compatible.
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/coflowConfigVersion.cmake"
                                   VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/coflowConfig.cmake" "${PROJECT_BINARY_DIR}/coflowConfigVersion.cmake"
          DESTINATION "${COFLOW_CMAKE_DIR}")
endif()

# The Debian package: `cpack -G DEB` in the build folder -> coflow_<version>_<arch>.deb there.
# Fast DDS, yaml-cpp, spdlog, OMPL... are Debian's own packages (deploy/scripts/packages.txt),
# linked as shared libraries from /usr/lib; coflow's libraries are static. dpkg-shlibdeps
# turns the executables' shared libraries into the Depends line, and no RUNPATH is needed.
set(CPACK_PACKAGE_NAME coflow)
set(CPACK_PACKAGE_VENDOR "coflow")
set(CPACK_PACKAGE_CONTACT "coflow maintainers <coflow@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Cooperative aerial manipulators carrying one payload: processes, coflow tool, plots")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # coflow_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Onboard computers get the code without its debug info (the build tree keeps it).
set(CPACK_STRIP_FILES ON)
# What the executables start or read beyond their libraries: the plot scripts (coflow plot,
# coflow demo) and coflow launch's ssh/scp.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy, openssh-client")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "openssh-server, libeigen3-dev")
include(CPack)

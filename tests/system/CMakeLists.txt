# Multi-process system tests: real coflow processes on loopback DDS.
if(NOT COFLOW_WITH_DDS OR NOT TARGET coflow_sim OR NOT TARGET coflow_agent OR NOT TARGET coflow_planner)
  return()
endif()
find_package(nlohmann_json REQUIRED)
coflow_add_test(NAME system_tests SOURCES system_test.cpp
  LIBS coflow::config coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 300 LABELS system)
add_dependencies(system_tests coflow coflow_sim coflow_agent coflow_planner)
# Runs that cannot hurt each other or the user: partitions, no orphans, user files, no shell.
coflow_add_test(NAME isolation_tests SOURCES isolation_test.cpp
  LIBS coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 300 LABELS system)
add_dependencies(isolation_tests coflow coflow_sim coflow_agent coflow_planner)
# coflow compare as a user runs it: folders it owns, the user's files flown and left alone,
# the --count cap (offline: no DDS, no other process).
if(TARGET coflow_planner_compare)
  coflow_add_test(NAME compare_cli_tests SOURCES compare_cli_test.cpp
    LIBS coflow::planner_compare coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 300 LABELS system)
  add_dependencies(compare_cli_tests coflow)
endif()
# Mutated scenario files through coflow plan (hundreds) and coflow run (a sample).
coflow_add_test(NAME scenario_fuzz_tests SOURCES scenario_fuzz_test.cpp
  LIBS coflow::runtime coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 600 LABELS system)
add_dependencies(scenario_fuzz_tests coflow coflow_sim coflow_agent coflow_planner)
# Wall-clock runs, faults injected into them: timing is what they measure, so they run alone.
# The hot-standby planner: lockstep truth with a standby and with the primary killed, and a
# takeover on the wall clock (SERIAL: a wall-clock flight).
coflow_add_test(NAME standby_tests SOURCES standby_test.cpp
  LIBS coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 300 LABELS system SERIAL)
add_dependencies(standby_tests coflow coflow_sim coflow_agent coflow_planner)

# Restart and rejoin: an agent and the motion-capture bridge killed in flight and started again.
coflow_add_test(NAME restart_tests SOURCES restart_test.cpp
  LIBS coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 300 LABELS system SERIAL)
add_dependencies(restart_tests coflow coflow_sim coflow_agent coflow_planner coflow_mocap_bridge)

coflow_add_test(NAME wall_tests SOURCES wall_test.cpp
  LIBS coflow::runtime coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 120 LABELS system SERIAL)
add_dependencies(wall_tests coflow_sim coflow_agent coflow_planner)
# Two onboard computers as network namespaces joined by a veth pair (needs root; skips
# itself otherwise). Alone: it creates and removes interfaces.
coflow_add_test(NAME netns_tests SOURCES netns_test.cpp
  LIBS coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 300 LABELS system SERIAL)
add_dependencies(netns_tests coflow_sim coflow_agent coflow_planner)
if(TARGET coflow_mocap_bridge)
  add_dependencies(system_tests coflow_mocap_bridge)
  add_dependencies(wall_tests coflow_mocap_bridge)
endif()
# Plate teams (N = 3, 4) through obstacles in lockstep (issue 12).
coflow_add_test(NAME team_system_tests SOURCES team_test.cpp
  LIBS coflow::config coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 300 LABELS system)
add_dependencies(team_system_tests coflow coflow_sim coflow_agent coflow_planner)
# The PX4 path: bridges, the simulator speaking PX4 with the stand-in, a lockstep flight and a
# bridge killed on the wall clock (timing, so alone).
if(TARGET coflow_px4_bridge)
  coflow_add_test(NAME px4_system_tests SOURCES px4_test.cpp
    LIBS coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 600 LABELS system SERIAL)
  add_dependencies(px4_system_tests coflow coflow_sim coflow_agent coflow_planner coflow_px4_bridge)
endif()
# coflow launch over real OpenSSH between three network namespaces on a bridge, an sshd
# in each (needs root and openssh-server; skips otherwise). Alone: it creates and removes
# interfaces. The LaunchInventory tests need neither.
coflow_add_test(NAME launch_tests SOURCES launch_test.cpp
  LIBS coflow::net_team coflow::test_support coflow::mcap nlohmann_json::nlohmann_json TIMEOUT 400 LABELS system SERIAL)
add_dependencies(launch_tests coflow coflow_sim coflow_agent coflow_planner)
# The team over a lossy Wi-Fi: four namespaces on a bridge, coflow_netem on every link, a cut
# (needs root, iptables, openssh-server; skips otherwise). Alone: it makes interfaces.
if(TARGET coflow_net_team)
  coflow_add_test(NAME wifi_tests SOURCES wifi_test.cpp
    LIBS coflow::net_team nlohmann_json::nlohmann_json TIMEOUT 300 LABELS system SERIAL)
  add_dependencies(wifi_tests coflow coflow_sim coflow_agent coflow_planner coflow_netem)
endif()
# The inspection commands against real files and a live wall-clock run: coflow check,
# coflow topic list / echo / hz (hz measures a rate: alone).
coflow_add_test(NAME inspect_tests SOURCES inspect_test.cpp
  LIBS coflow::dds coflow::test_support nlohmann_json::nlohmann_json TIMEOUT 180 LABELS system SERIAL)
add_dependencies(inspect_tests coflow coflow_sim coflow_agent coflow_planner)

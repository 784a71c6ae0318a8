# A program of one's own on coflow's planner core, built against the installed package:
#   cmake -S examples/plan_path -B /tmp/plan_path -DCMAKE_PREFIX_PATH=<coflow's prefix>
#   cmake --build /tmp/plan_path && /tmp/plan_path/plan_path
# (tests/tools runs exactly this against a temporary install.)
cmake_minimum_required(VERSION 3.22)
project(plan_path LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(coflow 0.1 CONFIG REQUIRED)
add_executable(plan_path main.cpp)
target_link_libraries(plan_path PRIVATE coflow::planner_core)

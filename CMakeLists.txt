cmake_minimum_required(VERSION 3.25)
project(fulcrum VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Reproducible floating point: no contraction into FMA, no fast-math, -O2 in release.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra -Wpedantic)

option(FULCRUM_BUILD_TESTS "Build the test suite" ON)
option(FULCRUM_BUILD_BENCH "Build the benchmarks" ON)
option(FULCRUM_ORACLE_MUJOCO "Cross-check against MuJoCo in the tests when it is installed" ON)
option(FULCRUM_PEERS "Build the peer-engine adapters, comparisons and benchmarks (bench/peers, docs/peers.md)" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FulcrumMujoco)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)

# Where the shared robot models live (tests skip when the folder is absent).
set(FULCRUM_SHARED_ROBOTS "${CMAKE_SOURCE_DIR}/../shared/robots" CACHE PATH "Folder of public robot URDFs")

add_subdirectory(engine)
add_subdirectory(robots)
add_subdirectory(control)
add_subdirectory(apps)

# Peer engines (MuJoCo, DART, Bullet, Simbody, KDL, ODE), each optional.
if(FULCRUM_PEERS)
  add_subdirectory(bench/peers)
endif()

if(FULCRUM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FULCRUM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

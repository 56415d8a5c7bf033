cmake_minimum_required(VERSION 3.25)
project(fulcrum VERSION 0.2.0 LANGUAGES C CXX)

# As the top-level project the tests, benchmarks and peers are on by default;
# as a subproject (add_subdirectory / FetchContent) they are off.
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(FULCRUM_IS_TOP_LEVEL ON)
else()
  set(FULCRUM_IS_TOP_LEVEL OFF)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
if(FULCRUM_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  # -O3 in release; reproducible floating point (-ffp-contract=off, no
  # fast-math) is a PUBLIC option of fulcrum::engine, so it reaches every
  # target and every consumer that includes the inline headers.
  set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
  set(CMAKE_C_FLAGS_RELEASE "-O3 -DNDEBUG")
  # Every library of the build tree in <build>/lib (as in an installed prefix).
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
endif()
add_compile_options($<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off> $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-ffp-contract=off>)
set(FULCRUM_WARNINGS -Wall -Wextra -Wpedantic)

option(FULCRUM_BUILD_TESTS "Build the test suite" ${FULCRUM_IS_TOP_LEVEL})
option(FULCRUM_BUILD_BENCH "Build the benchmarks" ${FULCRUM_IS_TOP_LEVEL})
option(FULCRUM_ORACLE_MUJOCO "Cross-check against MuJoCo in the tests when it is installed" ON)
option(FULCRUM_PEERS "Build the peer-engine adapters, comparisons and benchmarks (bench/peers, docs/peers.md)" ${FULCRUM_IS_TOP_LEVEL})
option(FULCRUM_SHARED "Build the libraries as shared libraries (OFF: static)" ON)
option(FULCRUM_PYTHON "Build the Python module (pybind11, NumPy)" ON)
option(FULCRUM_INSTALL "Generate the install rules" ON)
option(FULCRUM_FUZZ "Build the libFuzzer targets (tests/fuzz, docs/fuzzing.md; clang only): everything under ASan + UBSan, static" OFF)
option(FULCRUM_SANITIZE "Build everything under AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer)" OFF)
option(FULCRUM_NATIVE "Tune the code for the build machine (-march=native; -ffp-contract=off stays): not portable, and the state hashes may differ from the portable build's (scripts/native_hashes.sh)" OFF)
if(FULCRUM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FULCRUM_FUZZ needs clang (configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang)")
  endif()
  set(FULCRUM_SHARED OFF CACHE BOOL "" FORCE)
  set(FULCRUM_PYTHON OFF CACHE BOOL "" FORCE)
  # Every library is instrumented for coverage and checked; the hashes that
  # guard logs and checkpoints are skipped so that mutations reach past them.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FULCRUM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(FULCRUM_NATIVE)
  # -mno-fma on x86: with __FMA__ Eigen computes pmadd with explicit FMA
  # instructions (-ffp-contract=off does not stop those), which changes every
  # state hash from the first step; without FMA the native build simulates bit
  # for bit like the portable one (scripts/native_hashes.sh).
  set(_native -march=native)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|i.86)$")
    list(APPEND _native -mno-fma)
  endif()
  add_compile_options("$<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:${_native}>" "$<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:${_native}>")
  string(JOIN " " _native_text ${_native})
  message(STATUS "FULCRUM_NATIVE: ${_native_text} (binaries for this machine only; -ffp-contract=off kept)")
endif()
set(BUILD_SHARED_LIBS ${FULCRUM_SHARED})

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(FulcrumTargets)
include(FulcrumMujoco)

# Relative RPATHs: an installed prefix can be moved (docs/embedding.md).
file(RELATIVE_PATH _lib_from_bin "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}" "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")
set(FULCRUM_BIN_RPATH "$ORIGIN/${_lib_from_bin}")
set(CMAKE_INSTALL_RPATH "$ORIGIN")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# Where the shared robot models live (tests skip when the folder is absent).
set(FULCRUM_SHARED_ROBOTS "${PROJECT_SOURCE_DIR}/../shared/robots" CACHE PATH "Folder of public robot URDFs")

# Before any subdirectory: bindings/ and tests/ register tests.
if(FULCRUM_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(engine)
add_subdirectory(robots)
add_subdirectory(control)
add_subdirectory(scenarios)
add_subdirectory(viewer/page)
add_subdirectory(bindings)
add_subdirectory(apps)

# The build tree's data folder, laid out as an installed prefix's
# share/fulcrum, so that <build>/apps/fulcrum finds it as <exe>/../share/fulcrum.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/fulcrum/robots ${PROJECT_BINARY_DIR}/share/fulcrum/scripts)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/robots/models ${PROJECT_BINARY_DIR}/share/fulcrum/robots/models SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_BINARY_DIR}/share/fulcrum/scenarios SYMBOLIC)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scripts/plot_run.py ${PROJECT_BINARY_DIR}/share/fulcrum/scripts/plot_run.py SYMBOLIC)
# fulcrum view: the page template, its modules and viewer/node_modules (npm ci).
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/viewer ${PROJECT_BINARY_DIR}/share/fulcrum/viewer SYMBOLIC)

if(FULCRUM_INSTALL)
  include(FulcrumInstall)
endif()

# Peer engines (MuJoCo, DART, Bullet, Simbody, KDL, ODE), each optional.
if(FULCRUM_PEERS)
  add_subdirectory(bench/peers)
endif()

if(FULCRUM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FULCRUM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(FULCRUM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

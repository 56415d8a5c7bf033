find_package(GTest REQUIRED)
include(GoogleTest)

# fulcrum_add_test(NAME source... [LIBS lib...] [PREFIX text])
# PREFIX is put before each discovered test name (e.g. "test_cli." so that
# `ctest -R cli` selects them).
function(fulcrum_add_test name)
  cmake_parse_arguments(T "" "PREFIX" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE fulcrum::scenario GTest::gtest GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FULCRUM_SHARED_ROBOTS="${FULCRUM_SHARED_ROBOTS}"
    FULCRUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FULCRUM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  if(T_PREFIX)
    gtest_discover_tests(${name} TEST_PREFIX "${T_PREFIX}" DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Engine tests (one file per algorithm family).
fulcrum_add_test(test_spatial spatial_test.cpp)
fulcrum_add_test(test_sincos sincos_test.cpp)
fulcrum_add_test(test_model model_test.cpp)
fulcrum_add_test(test_analytic analytic_test.cpp)
fulcrum_add_test(test_identities identities_test.cpp)
target_include_directories(test_identities PRIVATE ${PROJECT_SOURCE_DIR})  # bench/engine_hooks.h
fulcrum_add_test(test_translation translation_test.cpp)
fulcrum_add_test(test_no_alloc no_alloc_test.cpp)
fulcrum_add_test(test_urdf urdf_test.cpp)

# MuJoCo as an independent oracle (docs/oracle.md), only when MuJoCo is installed.
if(FULCRUM_ORACLE_MUJOCO)
  fulcrum_find_mujoco()
  if(FULCRUM_HAVE_MUJOCO)
    # Tests are named oracle.* so that `ctest -R oracle` selects them.
    fulcrum_add_test(test_oracle_mujoco oracle_mujoco_test.cpp ${PROJECT_SOURCE_DIR}/bench/peers/mujoco_adapter.cpp
                     LIBS mujoco::mujoco urdfdom::urdfdom_model PREFIX "oracle.")
    target_include_directories(test_oracle_mujoco PRIVATE ${PROJECT_SOURCE_DIR})
  else()
    message(STATUS "MuJoCo not found: the MuJoCo oracle tests are not built")
  endif()
endif()

# The `fulcrum` command-line tool, run as a subprocess (docs/cli.md).
fulcrum_add_test(test_cli cli_test.cpp LIBS nlohmann_json::nlohmann_json PREFIX "test_cli.")
fulcrum_add_test(test_bad_input bad_input_test.cpp LIBS nlohmann_json::nlohmann_json PREFIX "test_bad_input.")
foreach(_t IN ITEMS test_cli test_bad_input)
  add_dependencies(${_t} fulcrum)
  target_compile_definitions(${_t} PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum>")
endforeach()

# Simulation: sole contact and the World (docs/contact.md), servo actuators (docs/simulation.md).
fulcrum_add_test(test_sim_contact sim_contact_test.cpp)
fulcrum_add_test(test_sim_geometry sim_geometry_test.cpp)
fulcrum_add_test(test_collision_scenario collision_scenario_test.cpp)
fulcrum_add_test(test_sim_actuator sim_actuator_test.cpp)

# Control: transfer functions and the torque-loop analysis.
fulcrum_add_test(test_control_tf control_tf_test.cpp LIBS fulcrum::control)
fulcrum_add_test(test_torque_rig torque_rig_test.cpp LIBS fulcrum::control)

# Simulation logs, replay, checkpoints and JSON scenarios (docs/logs.md); runs the CLI.
fulcrum_add_test(test_sim_log sim_log_test.cpp LIBS fulcrum::io nlohmann_json::nlohmann_json PREFIX "test_sim_log.")
add_dependencies(test_sim_log fulcrum)
target_compile_definitions(test_sim_log PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum>")

# YAML scenarios and `fulcrum run` (docs/scenarios.md); tests are named
# scenario.* so that `ctest -R scenario` selects them.
fulcrum_add_test(test_scenario scenario_test.cpp LIBS fulcrum::scenario nlohmann_json::nlohmann_json PREFIX "scenario.")
add_dependencies(test_scenario fulcrum)
target_compile_definitions(test_scenario PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum>")

# `fulcrum bode` (docs/control.md).
fulcrum_add_test(test_bode_cli bode_cli_test.cpp LIBS fulcrum::control PREFIX "test_bode_cli.")
add_dependencies(test_bode_cli fulcrum)
target_compile_definitions(test_bode_cli PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum>")

# Seeded sensor noise (docs/simulation.md).
fulcrum_add_test(test_sim_noise sim_noise_test.cpp PREFIX "test_sim_noise.")

# Balance inputs from IMU + encoders (docs/control.md).
fulcrum_add_test(test_momentum_estimator momentum_estimator_test.cpp LIBS fulcrum::control)
fulcrum_add_test(test_balance balance_test.cpp LIBS fulcrum::control)

# Joint motion tracking along keyframes (docs/control.md, "Motion tracking").
fulcrum_add_test(test_trajectory trajectory_test.cpp LIBS fulcrum::control)

# The project's 26-DOF humanoid model (robots/models/humanoid26.urdf, docs/robots.md);
# reads the visual shapes with urdfdom for the floor-clearance checks and the key
# poses printed in docs/robots.md; runs `fulcrum info` on the model.
fulcrum_add_test(test_humanoid_model humanoid_model_test.cpp LIBS urdfdom::urdfdom_model nlohmann_json::nlohmann_json)
add_dependencies(test_humanoid_model fulcrum)
target_compile_definitions(test_humanoid_model PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum>")

# The balance loop in closed loop on the paper pendulum and the humanoid (docs/control.md).
fulcrum_add_test(test_balance_pendulum balance_pendulum_test.cpp LIBS fulcrum::control)
fulcrum_add_test(test_balance_humanoid balance_humanoid_test.cpp LIBS fulcrum::control)

# The paper's experiments from scenarios/ through `fulcrum run` (docs/paper-reproduction.md).
fulcrum_add_test(test_paper_scenarios paper_scenarios_test.cpp LIBS nlohmann_json::nlohmann_json PREFIX "scenario.paper.")
add_dependencies(test_paper_scenarios fulcrum)
target_compile_definitions(test_paper_scenarios PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum>")

# Agreement with the peer engines (bench/peers, docs/peers.md); `ctest -R peers`.
if(TARGET fulcrum_peers)
  fulcrum_add_test(test_peers peers_test.cpp LIBS fulcrum::peers PREFIX "peers.")
  fulcrum_add_test(test_peers_compare peers_compare_test.cpp LIBS nlohmann_json::nlohmann_json PREFIX "peers.")
  add_dependencies(test_peers_compare fulcrum_compare)
  target_compile_definitions(test_peers_compare PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum_compare>")
endif()
fulcrum_add_test(test_sim_integrator sim_integrator_test.cpp)

# Install -> move the prefix -> consume with find_package, pkg-config and
# Python; the layering of the libraries (tests/install/, docs/embedding.md).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/install/CMakeLists.txt)
  add_subdirectory(install)
endif()

# The World's embedding API: step split, flat state, status on divergence (docs/simulation.md).
fulcrum_add_test(test_sim_world_api sim_world_api_test.cpp)

# Argument checks at the algorithms' entry points and singular articulated inertias (docs/conventions.md).
fulcrum_add_test(test_engine_checks engine_checks_test.cpp)
fulcrum_add_test(test_urdf_policy urdf_policy_test.cpp)

# Faults: kills, full disks, numerical edge cases (docs/fuzzing.md, "Faults").
fulcrum_add_test(test_faults fault_test.cpp)
add_dependencies(test_faults fulcrum)
target_compile_definitions(test_faults PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum>")

# fulcrum view (docs/viewer.md): the command's inputs and outputs (node, no
# browser), and the page in Debian's chromium headless. Both need node and
# viewer/node_modules (npm ci, run by scripts/setup.sh). They are registered
# either way: without node, or when chromium cannot start, they exit 77 (ctest:
# skipped, with the reason), except under CI=true, where either is a failure.
find_program(FULCRUM_NODE node)
set(_viewer_args --fulcrum $<TARGET_FILE:fulcrum> --repo ${PROJECT_SOURCE_DIR} --shared ${FULCRUM_SHARED_ROBOTS})
# The robots of ../shared/robots are their own entries (viewer.*_shared_robots),
# reported skipped (exit 77) when that folder is absent.
foreach(_t cli browser)
  foreach(_part own shared)
    set(_name viewer.${_t})
    if(_part STREQUAL "shared")
      set(_name viewer.${_t}_shared_robots)
    endif()
    if(FULCRUM_NODE)
      set(_cmd ${FULCRUM_NODE} ${PROJECT_SOURCE_DIR}/viewer/test/${_t}_test.mjs ${_viewer_args} --part ${_part}
               --work ${CMAKE_CURRENT_BINARY_DIR}/viewer_${_t}_${_part})
      if(_t STREQUAL "browser" AND _part STREQUAL "own")
        list(APPEND _cmd --screenshot ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser_kick.png)
      endif()
    else()
      set(_cmd ${FULCRUM_BASH} ${PROJECT_SOURCE_DIR}/viewer/test/no_node.sh ${_name})
    endif()
    add_test(NAME ${_name} COMMAND ${_cmd})
    set_tests_properties(${_name} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  endforeach()
endforeach()
# 45-60 s on an idle machine; 582 s measured on the 2-core machine under a full build.
set_tests_properties(viewer.browser viewer.browser_shared_robots PROPERTIES RUN_SERIAL TRUE TIMEOUT 1500)
if(NOT FULCRUM_NODE)
  message(STATUS "node not found: the viewer tests (viewer.cli, viewer.browser) will report skipped (failed under CI=true); scripts/setup.sh installs nodejs")
endif()

# The page library (fulcrum::view): meshes read by assimp (a COLLADA file the
# test writes), the shared G1 and H1 pages with every mesh within their size,
# signals.csv and summary.json checked against the log.
# The URDF's collision geometry (scenario::loadCollisionGeometry): a URDF and
# meshes written in the test's temp folder; the shared G1 and H1 when present.
fulcrum_add_test(test_collisions scenario_collisions_test.cpp PREFIX "collisions.")
fulcrum_add_test(test_view view_page_test.cpp LIBS fulcrum::view nlohmann_json::nlohmann_json PREFIX "view.")
target_compile_definitions(test_view PRIVATE FULCRUM_VIEWER_SOURCE="${PROJECT_SOURCE_DIR}/viewer")

# Sweeps (docs/sweeps.md): the sweep file, the variants, the thread pool, and
# `fulcrum sweep` as a subprocess (jobs 1 = jobs 2, kill and --resume, --logs).
fulcrum_add_test(test_sweep sweep_test.cpp PREFIX "sweep.")
add_dependencies(test_sweep fulcrum)
target_compile_definitions(test_sweep PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum>")

# docs/cli.md's synopsis and apps/cli/main.cpp's usage comment list every
# command and option of `fulcrum --help`, and nothing else.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME cli.usage COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/usage_test.py
         $<TARGET_FILE:fulcrum> ${PROJECT_SOURCE_DIR})

# Numbers do not depend on the process locale (de_DE.UTF-8 from scripts/setup.sh).
fulcrum_add_test(test_locale locale_test.cpp LIBS fulcrum::control nlohmann_json::nlohmann_json)

# Outputs with bounded memory (docs/scenarios.md, "Memory"): the peak resident
# set of `fulcrum run humanoid_kick`, `replay` and `log-csv` does not grow with
# the run's length. The 60 s vs 600 s comparison takes minutes and ~5 GB of
# scratch disk: only with -DFULCRUM_LONG_TESTS=ON (label "long").
find_program(FULCRUM_GNU_TIME time PATHS /usr/bin NO_DEFAULT_PATH)
if(FULCRUM_GNU_TIME)
  add_test(NAME memory.bounded_outputs COMMAND ${PROJECT_SOURCE_DIR}/bench/memory_bound.sh $<TARGET_FILE:fulcrum> 5 30)
  set_tests_properties(memory.bounded_outputs PROPERTIES TIMEOUT 900 LABELS memory RUN_SERIAL TRUE)
  option(FULCRUM_LONG_TESTS "Register the long tests (memory.bounded_outputs_long: 60 s vs 600 s runs)" OFF)
  if(FULCRUM_LONG_TESTS)
    add_test(NAME memory.bounded_outputs_long COMMAND ${PROJECT_SOURCE_DIR}/bench/memory_bound.sh $<TARGET_FILE:fulcrum> 60 600)
    set_tests_properties(memory.bounded_outputs_long PROPERTIES TIMEOUT 3600 LABELS "long;memory" RUN_SERIAL TRUE)
  endif()
else()
  message(STATUS "/usr/bin/time not found: memory.bounded_outputs is not registered (Debian package 'time')")
endif()

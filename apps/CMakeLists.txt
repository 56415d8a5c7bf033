# Simulation logs, checkpoints and JSON scenarios (engine/sim/log.*, engine/sim/
# scenario_json.*). A library of its own because scenarios load URDFs, so it
# sits above fulcrum::robots (which itself depends on fulcrum::engine).
add_library(fulcrum_sim_io
  ${PROJECT_SOURCE_DIR}/engine/sim/log.cpp
  ${PROJECT_SOURCE_DIR}/engine/sim/scenario_json.cpp
)
add_library(fulcrum::sim_io ALIAS fulcrum_sim_io)
target_link_libraries(fulcrum_sim_io PUBLIC fulcrum::engine fulcrum::robots nlohmann_json::nlohmann_json)

# The `fulcrum` command-line tool. The target is defined here (not in a
# subdirectory) so that the executable lands at <build>/apps/fulcrum.
add_executable(fulcrum
  fulcrum/main.cpp
  fulcrum/common.cpp
  fulcrum/states.cpp
  fulcrum/evaluate.cpp
  fulcrum/commands.cpp
  fulcrum/sim_commands.cpp
  fulcrum/bode_command.cpp
  fulcrum/run_command.cpp
)
target_link_libraries(fulcrum PRIVATE
  fulcrum::engine fulcrum::robots fulcrum::sim_io fulcrum::control CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(fulcrum PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fulcrum PRIVATE
  FULCRUM_BUNDLED_ROBOT="${PROJECT_SOURCE_DIR}/robots/models/pendulum_foot.urdf")

# YAML scenarios and their runner (docs/scenarios.md): the library behind
# `fulcrum run`, usable by tests and other tools.
add_library(fulcrum_scenario
  scenario/load.cpp
  scenario/runner.cpp
)
add_library(fulcrum::scenario ALIAS fulcrum_scenario)
target_include_directories(fulcrum_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fulcrum_scenario PUBLIC fulcrum::sim_io fulcrum::control fulcrum::robots PRIVATE yaml-cpp)
target_link_libraries(fulcrum PRIVATE fulcrum::scenario)
target_compile_definitions(fulcrum PRIVATE FULCRUM_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/plot_run.py")

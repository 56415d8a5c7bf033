# The `fulcrum` command-line tool. The target is defined here (not in a
# subdirectory) so that the executable lands at <build>/apps/fulcrum. The
# commands are a static library of their own, so that the fuzz targets
# (tests/fuzz) drive the same code as the tool.
add_library(fulcrum_cli_commands STATIC
  cli/common.cpp
  cli/states.cpp
  cli/evaluate.cpp
  cli/commands.cpp
  cli/sim_commands.cpp
  cli/bode_command.cpp
  cli/run_command.cpp
  cli/view_command.cpp
  cli/sweep_command.cpp
)
target_link_libraries(fulcrum_cli_commands PUBLIC
  fulcrum::engine fulcrum::robots fulcrum::io fulcrum::control fulcrum::scenario fulcrum::view CLI11::CLI11 nlohmann_json::nlohmann_json fulcrum_internal_json)
target_compile_options(fulcrum_cli_commands PRIVATE ${FULCRUM_WARNINGS})

add_executable(fulcrum cli/main.cpp)
target_link_libraries(fulcrum PRIVATE fulcrum_cli_commands)
target_compile_options(fulcrum PRIVATE ${FULCRUM_WARNINGS})
set_target_properties(fulcrum PROPERTIES INSTALL_RPATH "${FULCRUM_BIN_RPATH}")

# libFuzzer targets (docs/fuzzing.md), built with -DFULCRUM_FUZZ=ON by clang:
# scripts/fuzz.sh TARGET SECONDS runs one on its corpus in corpus/<target>.
set(_fuzz_defs FULCRUM_FUZZ_ASSETS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/assets" FULCRUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

function(fulcrum_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_definitions(${name} PRIVATE ${_fuzz_defs})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

fulcrum_fuzz_target(fuzz_urdf fulcrum::robots fulcrum::engine)
fulcrum_fuzz_target(fuzz_scenario fulcrum::scenario)
fulcrum_fuzz_target(fuzz_dynamics fulcrum_cli_commands)
fulcrum_fuzz_target(fuzz_log fulcrum_cli_commands)
fulcrum_fuzz_target(fuzz_checkpoint fulcrum::scenario fulcrum::io)

add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE fulcrum::scenario fulcrum::io)
target_compile_definitions(fuzz_make_seeds PRIVATE ${_fuzz_defs})

# Benchmarks (Google Benchmark). Built with the project's flags (-O2 -ffp-contract=off,
# no -ffast-math, no -march): run bench/run.sh for a release build and JSON output.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found (libbenchmark-dev): benchmarks skipped")
  return()
endif()

# Per-robot algorithms on the shared URDFs (skipped at run time when the folder is absent).
add_executable(fulcrum_bench_algorithms bench_algorithms.cpp)
target_link_libraries(fulcrum_bench_algorithms PRIVATE fulcrum::engine fulcrum::sim fulcrum::robots benchmark::benchmark)
target_compile_definitions(fulcrum_bench_algorithms PRIVATE FULCRUM_SHARED_ROBOTS="${FULCRUM_SHARED_ROBOTS}")

# Synthetic chains and binary trees of 8..1024 bodies (engine only).
add_executable(fulcrum_bench_scaling bench_scaling.cpp)
target_link_libraries(fulcrum_bench_scaling PRIVATE fulcrum::engine benchmark::benchmark)

foreach(t fulcrum_bench_algorithms fulcrum_bench_scaling)
  target_include_directories(${t} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()

# World::step() on a standing humanoid (shared G1; skipped when absent) and the
# bundled pendulum, with its contact / kinematics / ABA split (docs/simulation.md).
add_executable(fulcrum_bench_step bench_step.cpp)
target_link_libraries(fulcrum_bench_step PRIVATE fulcrum::engine fulcrum::sim fulcrum::robots benchmark::benchmark)
target_compile_definitions(fulcrum_bench_step PRIVATE FULCRUM_SHARED_ROBOTS="${FULCRUM_SHARED_ROBOTS}"
                           FULCRUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(fulcrum_bench_step PRIVATE ${PROJECT_SOURCE_DIR})

# World::step() with 0 to 200 collision spheres touching the ground or clear of it (docs/contact.md).
add_executable(fulcrum_bench_geometry bench_geometry.cpp)
target_link_libraries(fulcrum_bench_geometry PRIVATE fulcrum::engine fulcrum::sim benchmark::benchmark)

# The humanoid kick's step in three layers: ABA, World::step(), the scenario's
# step with its controller and outputs (scenarios/humanoid_kick.yaml).
add_executable(fulcrum_bench_layers bench_layers.cpp)
target_link_libraries(fulcrum_bench_layers PRIVATE fulcrum::engine fulcrum::sim fulcrum::scenario benchmark::benchmark)
target_compile_definitions(fulcrum_bench_layers PRIVATE FULCRUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(fulcrum_bench_layers PRIVATE ${FULCRUM_WARNINGS})

# What bounds each algorithm: counted instructions and flops per call under
# callgrind, the core's clock, the trigonometry (bench/floor.py, docs/performance.md).
add_executable(fulcrum_bench_floor floor.cpp)
target_link_libraries(fulcrum_bench_floor PRIVATE fulcrum::engine fulcrum::robots ${CMAKE_DL_LIBS})
target_include_directories(fulcrum_bench_floor PRIVATE ${PROJECT_SOURCE_DIR})

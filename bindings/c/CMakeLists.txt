# fulcrum::c: the C API (include/fulcrum/fulcrum.h, C99 and C++). A C program
# links fulcrum_c alone: the C++ libraries behind it are private dependencies
# of the shared library (docs/embedding.md).
fulcrum_add_library(c c
  SOURCES src/fulcrum_c.cpp
  PRIVATE fulcrum::scenario fulcrum::io fulcrum::sim fulcrum::robots fulcrum::engine)
# Only the fulcrum_* functions of the header are exported (FULCRUM_C_API).
set_target_properties(fulcrum_c PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

if(FULCRUM_BUILD_TESTS)
  # The C API test, compiled as C99 (tests/c/c_api_test.c): every function,
  # its failure paths, and the numbers (dynamics identities, hand-checked
  # centroidal values, an external PD controller written in C).
  add_executable(fulcrum_c_api_test ${PROJECT_SOURCE_DIR}/tests/c/c_api_test.c)
  target_link_libraries(fulcrum_c_api_test PRIVATE fulcrum::c m)
  set_target_properties(fulcrum_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(fulcrum_c_api_test PRIVATE ${FULCRUM_WARNINGS})
  target_compile_definitions(fulcrum_c_api_test PRIVATE
    FULCRUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FULCRUM_C_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data/c"
    FULCRUM_SHARED_ROBOTS="${FULCRUM_SHARED_ROBOTS}" FULCRUM_EXPECTED_VERSION="${PROJECT_VERSION}")
  add_test(NAME c_api.c COMMAND fulcrum_c_api_test)
  # Under a comma-decimal locale (77: de_DE.UTF-8 missing, a failure under CI=true).
  add_test(NAME c_api.locale COMMAND fulcrum_c_api_test --locale)
  set_tests_properties(c_api.locale PROPERTIES SKIP_RETURN_CODE 77)
  # The state hash against `fulcrum run --duration` itself: the CLI writes
  # summary.json, the C test steps the same scenario as many steps and
  # compares (the fixture's push at 0.5 s lies inside the 0.6 s).
  # (apps/ comes after bindings/: the target is resolved at generation.)
  if(EXISTS ${PROJECT_SOURCE_DIR}/apps/CMakeLists.txt)
    add_test(NAME c_api.cli_run
      COMMAND $<TARGET_FILE:fulcrum> run ${PROJECT_SOURCE_DIR}/tests/data/c/pendulum_hold.yaml --duration 0.6
              --out ${CMAKE_CURRENT_BINARY_DIR}/cli_hold -q)
    set_tests_properties(c_api.cli_run PROPERTIES FIXTURES_SETUP c_api_cli)
    add_test(NAME c_api.cli_hash
      COMMAND fulcrum_c_api_test --cli-summary ${CMAKE_CURRENT_BINARY_DIR}/cli_hold/summary.json
              ${PROJECT_SOURCE_DIR}/tests/data/c/pendulum_hold.yaml 2400)
    set_tests_properties(c_api.cli_hash PROPERTIES FIXTURES_REQUIRED c_api_cli)
  endif()

  # The C API against the C++ API bit for bit, the state hash against the
  # runner behind `fulcrum run` (summary.json), and no heap allocation per
  # call or per step (tests/c/c_api_parity_test.cpp).
  add_executable(fulcrum_c_api_parity_test ${PROJECT_SOURCE_DIR}/tests/c/c_api_parity_test.cpp)
  target_link_libraries(fulcrum_c_api_parity_test PRIVATE fulcrum::c fulcrum::scenario fulcrum::robots fulcrum::engine)
  target_include_directories(fulcrum_c_api_parity_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(fulcrum_c_api_parity_test PRIVATE ${FULCRUM_WARNINGS})
  target_compile_definitions(fulcrum_c_api_parity_test PRIVATE
    FULCRUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FULCRUM_C_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data/c"
    FULCRUM_SHARED_ROBOTS="${FULCRUM_SHARED_ROBOTS}")
  add_test(NAME c_api.parity COMMAND fulcrum_c_api_parity_test ${CMAKE_CURRENT_BINARY_DIR}/parity_out)
  add_test(NAME c_api.parity_g1 COMMAND fulcrum_c_api_parity_test --g1)
  set_tests_properties(c_api.parity_g1 PROPERTIES SKIP_RETURN_CODE 77)

  # The example of docs/embedding.md, built as C99 and run.
  add_executable(fulcrum_c_embed_example ${PROJECT_SOURCE_DIR}/docs/examples/embed.c)
  target_link_libraries(fulcrum_c_embed_example PRIVATE fulcrum::c)
  set_target_properties(fulcrum_c_embed_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(fulcrum_c_embed_example PRIVATE ${FULCRUM_WARNINGS})
  add_test(NAME c_api.example
    COMMAND fulcrum_c_embed_example ${PROJECT_SOURCE_DIR}/robots/models/paper_pendulum.urdf
            ${PROJECT_SOURCE_DIR}/scenarios/pendulum_free_fall_2dof.yaml)

endif()

# ABA through the C++ call and through fulcrum_aba, side by side (bench/bench_c_api.cpp).
if(FULCRUM_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(fulcrum_bench_c_api ${PROJECT_SOURCE_DIR}/bench/bench_c_api.cpp)
    target_link_libraries(fulcrum_bench_c_api PRIVATE fulcrum::c fulcrum::engine fulcrum::robots benchmark::benchmark)
    target_include_directories(fulcrum_bench_c_api PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(fulcrum_bench_c_api PRIVATE FULCRUM_SHARED_ROBOTS="${FULCRUM_SHARED_ROBOTS}")
  endif()
endif()

find_package(GTest REQUIRED)
include(GoogleTest)

# fulcrum_add_test(NAME source... [LIBS lib...] [PREFIX text])
# PREFIX is put before each discovered test name (e.g. "test_cli." so that
# `ctest -R cli` selects them).
function(fulcrum_add_test name)
  cmake_parse_arguments(T "" "PREFIX" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE fulcrum::engine fulcrum::robots GTest::gtest GTest::gtest_main ${T_LIBS})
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
fulcrum_add_test(test_model model_test.cpp)
fulcrum_add_test(test_analytic analytic_test.cpp)
fulcrum_add_test(test_identities identities_test.cpp)
fulcrum_add_test(test_no_alloc no_alloc_test.cpp)
fulcrum_add_test(test_urdf urdf_test.cpp)

# The `fulcrum` command-line tool, run as a subprocess (docs/cli.md).
fulcrum_add_test(test_cli cli_test.cpp LIBS nlohmann_json::nlohmann_json PREFIX "test_cli.")
fulcrum_add_test(test_bad_input bad_input_test.cpp LIBS nlohmann_json::nlohmann_json PREFIX "test_bad_input.")
foreach(_t IN ITEMS test_cli test_bad_input)
  add_dependencies(${_t} fulcrum)
  target_compile_definitions(${_t} PRIVATE FULCRUM_CLI="$<TARGET_FILE:fulcrum>")
endforeach()

find_package(GTest REQUIRED)
include(GoogleTest)

# fulcrum_add_test(NAME source... [LIBS lib...])
function(fulcrum_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE fulcrum::engine fulcrum::robots GTest::gtest GTest::gtest_main ${T_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    FULCRUM_SHARED_ROBOTS="${FULCRUM_SHARED_ROBOTS}"
    FULCRUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FULCRUM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Engine tests (one file per algorithm family).
fulcrum_add_test(test_spatial spatial_test.cpp)
fulcrum_add_test(test_model model_test.cpp)
fulcrum_add_test(test_analytic analytic_test.cpp)
fulcrum_add_test(test_identities identities_test.cpp)
fulcrum_add_test(test_no_alloc no_alloc_test.cpp)
fulcrum_add_test(test_urdf urdf_test.cpp)

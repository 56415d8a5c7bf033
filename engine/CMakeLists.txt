# fulcrum::engine: spatial algebra, Model/Data and the rigid-body algorithms.
# Depends on Eigen only (checked by tests/layering_test.cmake).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/version.h.in ${PROJECT_BINARY_DIR}/include/fulcrum/version.h @ONLY)

fulcrum_add_library(engine engine
  SOURCES
    src/model.cpp
    src/data.cpp
    src/kinematics.cpp
    src/rnea.cpp
    src/crba.cpp
    src/aba.cpp
    src/centroidal.cpp
    src/robot_io.cpp
    src/check.cpp
    src/inputs.cpp
    src/numbers.cpp
  PUBLIC Eigen3::Eigen)
target_include_directories(fulcrum_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
# Reproducible floating point for the engine and for every consumer of its
# inline headers: no contraction into FMA, no fast-math.
target_compile_options(fulcrum_engine PUBLIC
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-ffp-contract=off$<SEMICOLON>-fno-fast-math>)

add_subdirectory(sim)
add_subdirectory(io)

add_library(fulcrum_engine
  model/model.cpp
  model/data.cpp
  algorithms/kinematics.cpp
  algorithms/rnea.cpp
  algorithms/crba.cpp
  algorithms/aba.cpp
  algorithms/centroidal.cpp
  sim/ground.cpp
  sim/contact.cpp
  sim/world.cpp
)
add_library(fulcrum::engine ALIAS fulcrum_engine)
target_include_directories(fulcrum_engine PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(fulcrum_engine PUBLIC Eigen3::Eigen)
target_compile_features(fulcrum_engine PUBLIC cxx_std_20)

add_library(fulcrum_robots
  urdf/urdf_loader.cpp
)
add_library(fulcrum::robots ALIAS fulcrum_robots)
target_link_libraries(fulcrum_robots PUBLIC fulcrum::engine PRIVATE urdfdom::urdfdom_model)

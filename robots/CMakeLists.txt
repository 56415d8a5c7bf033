# fulcrum::robots: URDF loading (the only user of urdfdom), the project's robot
# models, and where a URDF's mesh filenames point (mesh_path.h).
# TinyXML (urdfdom's own XML parser, a dependency of liburdfdom-dev) reads the
# joint graph first: urdfdom leaks a URDF whose joints form a loop.
find_path(FULCRUM_TINYXML_INCLUDE tinyxml.h REQUIRED)
find_library(FULCRUM_TINYXML_LIB tinyxml REQUIRED)
fulcrum_add_library(robots robots
  SOURCES src/urdf_loader.cpp src/mesh_path.cpp
  PUBLIC fulcrum::engine
  PRIVATE urdfdom::urdfdom_model ${FULCRUM_TINYXML_LIB})
target_include_directories(fulcrum_robots SYSTEM PRIVATE ${FULCRUM_TINYXML_INCLUDE})

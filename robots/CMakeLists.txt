# fulcrum::robots: URDF loading (the only user of urdfdom), the project's robot
# models, and URDF meshes: their paths and their triangles (read by assimp).
# TinyXML (urdfdom's own XML parser, a dependency of liburdfdom-dev) reads the
# joint graph first: urdfdom leaks a URDF whose joints form a loop.
find_path(FULCRUM_TINYXML_INCLUDE tinyxml.h REQUIRED)
find_library(FULCRUM_TINYXML_LIB tinyxml REQUIRED)
find_package(assimp REQUIRED)
fulcrum_add_library(robots robots
  SOURCES src/urdf_loader.cpp src/mesh.cpp
  PUBLIC fulcrum::engine
  PRIVATE urdfdom::urdfdom_model ${FULCRUM_TINYXML_LIB} assimp::assimp)
target_include_directories(fulcrum_robots SYSTEM PRIVATE ${FULCRUM_TINYXML_INCLUDE})

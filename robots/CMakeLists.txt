# fulcrum::robots: URDF loading (the only user of urdfdom) and the project's robot models.
# TinyXML (urdfdom's own XML parser, a dependency of liburdfdom-dev) reads the
# joint graph first: urdfdom leaks a URDF whose joints form a loop.
find_path(FULCRUM_TINYXML_INCLUDE tinyxml.h REQUIRED)
find_library(FULCRUM_TINYXML_LIB tinyxml REQUIRED)
fulcrum_add_library(robots robots
  SOURCES src/urdf_loader.cpp
  PUBLIC fulcrum::engine
  PRIVATE urdfdom::urdfdom_model ${FULCRUM_TINYXML_LIB})
target_include_directories(fulcrum_robots SYSTEM PRIVATE ${FULCRUM_TINYXML_INCLUDE})

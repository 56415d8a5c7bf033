# fulcrum::scenario: the YAML scenario format and its runner (docs/scenarios.md),
# and the simulated torque-loop rig behind `fulcrum bode --measure`.
# The URDF's collision geometry (collisions.h): meshes read by assimp (mesh.h,
# libassimp-dev; also the viewer's), their hulls by qhull (libqhull-dev, the
# reentrant C library). yaml-cpp, nlohmann-json, assimp and qhull are used in
# the .cpp files only.
find_package(assimp REQUIRED)
find_package(Qhull REQUIRED CONFIG)
fulcrum_add_library(scenario scenario
  SOURCES src/load.cpp src/runner.cpp src/outputs.cpp src/torque_rig.cpp src/sweep.cpp src/replay.cpp src/collisions.cpp src/mesh.cpp
  PUBLIC fulcrum::sim fulcrum::io fulcrum::control fulcrum::robots
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json assimp::assimp Qhull::qhull_r $<BUILD_INTERFACE:fulcrum_internal_json>)

# fulcrum::scenario: the YAML scenario format and its runner (docs/scenarios.md),
# and the simulated torque-loop rig behind `fulcrum bode --measure`.
# yaml-cpp and nlohmann-json are used in the .cpp files only.
fulcrum_add_library(scenario scenario
  SOURCES src/load.cpp src/runner.cpp src/outputs.cpp src/torque_rig.cpp src/sweep.cpp src/replay.cpp
  PUBLIC fulcrum::sim fulcrum::io fulcrum::control fulcrum::robots
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json $<BUILD_INTERFACE:fulcrum_internal_json>)

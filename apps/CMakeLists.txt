# The `fulcrum` command-line tool. The target is defined here (not in a
# subdirectory) so that the executable lands at <build>/apps/fulcrum.
add_executable(fulcrum
  fulcrum/main.cpp
  fulcrum/common.cpp
  fulcrum/states.cpp
  fulcrum/evaluate.cpp
  fulcrum/commands.cpp
)
target_link_libraries(fulcrum PRIVATE
  fulcrum::engine fulcrum::robots CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(fulcrum PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fulcrum PRIVATE
  FULCRUM_BUNDLED_ROBOT="${PROJECT_SOURCE_DIR}/robots/models/pendulum_foot.urdf")

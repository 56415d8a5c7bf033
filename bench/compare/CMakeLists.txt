# fulcrum_compare: pairwise differences between Fulcrum and the peers (docs/peers.md).
add_executable(fulcrum_compare compare.cpp)
target_link_libraries(fulcrum_compare PRIVATE fulcrum::peers CLI11::CLI11 nlohmann_json::nlohmann_json)

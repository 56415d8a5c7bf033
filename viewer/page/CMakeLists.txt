# fulcrum::view: the replay page of a run (docs/viewer.md), called by
# `fulcrum view` and the Python module's fulcrum.view. Meshes are read by
# fulcrum::scenario (scenario/mesh.h, assimp); nlohmann-json is used in the .cpp files only.
fulcrum_add_library(view view
  SOURCES src/view.cpp src/encode.cpp src/meshes.cpp src/geometry.cpp src/signals.cpp
  PUBLIC fulcrum::scenario fulcrum::io fulcrum::sim fulcrum::engine
  PRIVATE fulcrum::robots nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# The data folder from the installed library's folder (defaultViewerDir).
file(RELATIVE_PATH _view_lib_to_data "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}" "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/fulcrum")
target_compile_definitions(fulcrum_view PRIVATE FULCRUM_VIEW_LIB_TO_DATA="${_view_lib_to_data}")

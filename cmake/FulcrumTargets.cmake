# fulcrum_add_library(<name> <export-name> SOURCES ... [PUBLIC ...] [PRIVATE ...])
#
# One Fulcrum library: target fulcrum_<name>, alias fulcrum::<export-name>,
# public headers in <dir>/include (installed under include/ by the caller's
# install(DIRECTORY)), sources in <dir>/src. Shared by default (FULCRUM_SHARED),
# with VERSION/SOVERSION and a relative RPATH so that an installed prefix can be
# moved. The determinism flags reach consumers through INTERFACE options.
#
# Calls inside a library are direct: inline functions are hidden
# (VISIBILITY_INLINES_HIDDEN) and the exported ones cannot be interposed
# (-fno-semantic-interposition), so the algorithms' shared steps (pass.h) and
# one algorithm calling another are not routed through the PLT, and can be
# inlined. Neither flag changes floating-point semantics.
function(fulcrum_add_library name export_name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(fulcrum_${name} ${L_SOURCES})
  add_library(fulcrum::${export_name} ALIAS fulcrum_${name})
  set_target_properties(fulcrum_${name} PROPERTIES
    EXPORT_NAME ${export_name}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    POSITION_INDEPENDENT_CODE ON
    VISIBILITY_INLINES_HIDDEN ON)
  target_compile_options(fulcrum_${name} PRIVATE $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-semantic-interposition>)
  target_include_directories(fulcrum_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(fulcrum_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(fulcrum_${name} PUBLIC cxx_std_20)
  target_compile_options(fulcrum_${name} PRIVATE ${FULCRUM_WARNINGS})
  if(L_PUBLIC)
    target_link_libraries(fulcrum_${name} PUBLIC ${L_PUBLIC})
  endif()
  if(L_PRIVATE)
    target_link_libraries(fulcrum_${name} PRIVATE ${L_PRIVATE})
  endif()
  set_property(GLOBAL APPEND PROPERTY FULCRUM_LIBRARIES fulcrum_${name})
endfunction()

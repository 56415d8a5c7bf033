# Install rules: libraries, public headers, the CLI, the CMake package, the
# pkg-config file of the C API and the data (robots, scenarios, plot script).
# Nothing installed names a build- or source-tree path (tests/install/).
include(CMakePackageConfigHelpers)

get_property(_fulcrum_libs GLOBAL PROPERTY FULCRUM_LIBRARIES)
install(TARGETS ${_fulcrum_libs} EXPORT fulcrumTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS fulcrum RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Public headers: each library's include/ folder, and the generated version.h.
foreach(_dir engine/include engine/sim/include engine/io/include robots/include control/include
             scenarios/include viewer/page/include bindings/c/include)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${_dir})
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
            FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
  endif()
endforeach()
install(FILES ${PROJECT_BINARY_DIR}/include/fulcrum/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fulcrum)

set(FULCRUM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fulcrum)
install(EXPORT fulcrumTargets NAMESPACE fulcrum:: DESTINATION ${FULCRUM_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fulcrumConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fulcrumConfig.cmake INSTALL_DESTINATION ${FULCRUM_CMAKE_DIR})
# 0.x: a minor version may break the API, so only the same minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fulcrumConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fulcrumConfig.cmake ${PROJECT_BINARY_DIR}/fulcrumConfigVersion.cmake
  DESTINATION ${FULCRUM_CMAKE_DIR})

# pkg-config for the C API (relative to the .pc file's own location).
file(RELATIVE_PATH FULCRUM_PC_PREFIX_FROM_PC "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
if(TARGET fulcrum_c)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/fulcrum.pc.in ${PROJECT_BINARY_DIR}/fulcrum.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/fulcrum.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

# Data: share/fulcrum/{robots/models, scenarios, scripts}.
set(FULCRUM_DATA_DESTINATION ${CMAKE_INSTALL_DATADIR}/fulcrum)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/robots/models DESTINATION ${FULCRUM_DATA_DESTINATION}/robots
        FILES_MATCHING PATTERN "*.urdf")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenarios/ DESTINATION ${FULCRUM_DATA_DESTINATION}/scenarios
        FILES_MATCHING PATTERN "*.yaml" PATTERN "README.md" PATTERN "include" EXCLUDE PATTERN "src" EXCLUDE)
install(FILES ${PROJECT_SOURCE_DIR}/scripts/plot_run.py DESTINATION ${FULCRUM_DATA_DESTINATION}/scripts)
# fulcrum view's page sources and the library files it inlines (with their
# licenses). The library files are looked up when `cmake --install` runs, not at
# configure time (so an `npm ci` after configuring counts); when one is missing
# the install fails, naming it and the fix. -DFULCRUM_INSTALL_VIEWER=OFF
# installs no viewer (`fulcrum view` then needs --viewer-dir).
option(FULCRUM_INSTALL_VIEWER "Install fulcrum view's page files (needs viewer/node_modules: npm ci in viewer/)" ON)
if(FULCRUM_INSTALL_VIEWER)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/viewer/src DESTINATION ${FULCRUM_DATA_DESTINATION}/viewer)
  set(FULCRUM_VIEWER_LIBS
    three/build/three.core.js three/build/three.module.js three/examples/jsm/controls/OrbitControls.js three/LICENSE
    uplot/dist/uPlot.esm.js uplot/dist/uPlot.min.css uplot/LICENSE)
  install(CODE "
    set(_modules \"${PROJECT_SOURCE_DIR}/viewer/node_modules\")
    foreach(_f ${FULCRUM_VIEWER_LIBS})
      if(NOT EXISTS \"\${_modules}/\${_f}\")
        message(FATAL_ERROR \"fulcrum: \${_modules}/\${_f} is missing: the installed 'fulcrum view' would have no JavaScript. \"
                            \"Run 'npm ci' in ${PROJECT_SOURCE_DIR}/viewer (as scripts/setup.sh does) and install again, \"
                            \"or configure with -DFULCRUM_INSTALL_VIEWER=OFF.\")
      endif()
      get_filename_component(_d \"\${_f}\" DIRECTORY)
      file(INSTALL DESTINATION \"\${CMAKE_INSTALL_PREFIX}/${FULCRUM_DATA_DESTINATION}/viewer/node_modules/\${_d}\" TYPE FILE
           FILES \"\${_modules}/\${_f}\")
    endforeach()")
endif()

# The Python module `fulcrum` (pybind11 + NumPy): the package fulcrum/ with the
# pure-Python __init__.py and the extension _fulcrum. In the build tree the
# package is ${PROJECT_BINARY_DIR}/python/fulcrum, so that
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import fulcrum"
# works; installed, it is <prefix>/<libdir>/python3/dist-packages/fulcrum with a
# relative RPATH to <prefix>/<libdir> (the prefix can be moved).
#
# The module is built for the system interpreter (/usr/bin/python3, whose NumPy
# comes from the Debian packages) unless Python3_EXECUTABLE says otherwise.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the fulcrum module is built for")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
# Python3 being found, pybind11 uses it (pybind11NewTools) instead of a lookup of its own.
find_package(pybind11 CONFIG REQUIRED)

set(FULCRUM_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/fulcrum)
file(MAKE_DIRECTORY ${FULCRUM_PYTHON_PACKAGE_DIR})

pybind11_add_module(_fulcrum MODULE src/module.cpp)
target_link_libraries(_fulcrum PRIVATE fulcrum::engine fulcrum::robots fulcrum::sim fulcrum::io fulcrum::scenario fulcrum::view)
target_compile_options(_fulcrum PRIVATE ${FULCRUM_WARNINGS})
# The package-relative RPATH: <libdir>/python3/dist-packages/fulcrum -> <libdir>.
set(FULCRUM_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/fulcrum)
file(RELATIVE_PATH _py_to_lib "${CMAKE_INSTALL_PREFIX}/${FULCRUM_PYTHON_INSTALL_DIR}" "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")
string(REGEX REPLACE "/$" "" _py_to_lib "${_py_to_lib}")
set_target_properties(_fulcrum PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${FULCRUM_PYTHON_PACKAGE_DIR}
  INSTALL_RPATH "$ORIGIN/${_py_to_lib}")

# The pure-Python part, linked into the build tree's package (edits show at once).
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/fulcrum/__init__.py ${FULCRUM_PYTHON_PACKAGE_DIR}/__init__.py SYMBOLIC)

if(FULCRUM_INSTALL)
  install(TARGETS _fulcrum LIBRARY DESTINATION ${FULCRUM_PYTHON_INSTALL_DIR} COMPONENT python)
  install(FILES fulcrum/__init__.py DESTINATION ${FULCRUM_PYTHON_INSTALL_DIR} COMPONENT python)
endif()

if(FULCRUM_BUILD_TESTS)
  # One ctest per test file (tests/python/test_*.py), run by pytest on the
  # interpreter the module was built for.
  file(GLOB _py_tests CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/python/test_*.py)
  set(_py_env
    PYTHONPATH=${PROJECT_BINARY_DIR}/python
    FULCRUM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    FULCRUM_CLI=$<TARGET_FILE:fulcrum>
    FULCRUM_C_LIBRARY=$<TARGET_FILE:fulcrum_c>
    FULCRUM_SHARED_ROBOTS=${FULCRUM_SHARED_ROBOTS}
    PYTHONDONTWRITEBYTECODE=1
    MPLBACKEND=Agg)
  foreach(_t ${_py_tests})
    get_filename_component(_name ${_t} NAME_WE)
    string(REGEX REPLACE "^test_" "" _name ${_name})
    add_test(NAME python.${_name}
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_t}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    # A file whose tests pass but for skips is reported by ctest as skipped, not
    # passed (pytest's last line "N passed, M skipped in ..."; with a failure or
    # an error that line starts "K failed" or ends "K error", and does not match).
    set_tests_properties(python.${_name} PROPERTIES ENVIRONMENT "${_py_env}" LABELS python
                         SKIP_REGULAR_EXPRESSION "(^|\n)([0-9]+ passed, )?[0-9]+ skipped(, [0-9]+ (deselected|warnings?))* in [0-9.]+s")
  endforeach()
  # The worked example of docs/embedding.md.
  add_test(NAME python.example_embed
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/examples/embed.py ${CMAKE_CURRENT_BINARY_DIR}/embed_example.png)
  set_tests_properties(python.example_embed PROPERTIES ENVIRONMENT "${_py_env}" LABELS python)
endif()

# The Python module `wbmo` (pybind11): build/<preset>/python/wbmo.cpython-*.so, so that
#   PYTHONPATH=build/release/python python3 -c "import wbmo"
# works from the build tree, and `cmake --install` puts it into Python's dist-packages.
# Off with -DWBMO_PYTHON=OFF (the asan and fuzz presets: an extension under ASan needs libasan
# preloaded into the interpreter).
if(NOT WBMO_PYTHON)
  return()
endif()

# Debian's interpreter, which has python3-numpy and python3-scipy (a python3 earlier on PATH,
# e.g. pyenv's, may have neither); -DPython3_EXECUTABLE=... chooses another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

file(GLOB WBMO_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(wbmo_python MODULE ${WBMO_PYTHON_SOURCES})
pybind11_extension(wbmo_python)  # no "lib" prefix, the interpreter's suffix (.cpython-311-...so)
set_target_properties(wbmo_python PROPERTIES
  OUTPUT_NAME wbmo
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(wbmo_python PRIVATE pybind11::module ${WBMO_ALL_MODULES} wbmo_warnings)

# `cmake --install`: <prefix>/lib/python3.X/dist-packages (Debian's directory for modules not
# from a package; on sys.path for prefix /usr/local and /usr).
set(WBMO_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where `cmake --install` puts the wbmo Python module (relative: to the prefix)")
install(TARGETS wbmo_python LIBRARY DESTINATION ${WBMO_PYTHON_INSTALL_DIR} COMPONENT python)

# Tests: python3 unittest files, one ctest each, against the module of this build and the CLI.
if(WBMO_BUILD_TESTS)
  file(GLOB WBMO_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test ${WBMO_PYTHON_TESTS})
    get_filename_component(stem ${test} NAME_WE)
    add_test(NAME python.${stem}
             COMMAND ${Python3_EXECUTABLE} -m unittest -v ${stem}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python.${stem} PROPERTIES
      TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;WBMO_BINARY=$<TARGET_FILE:wbmo>;WBMO_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  # examples/scipy_cobyla.py with 3 roll-outs each: it runs, and the first points and F of
  # scipy's and our COBYLA agree (the script exits non-zero when F differs at the same x).
  add_test(NAME python.example_scipy_cobyla
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/scipy_cobyla.py --budget 3)
  set_tests_properties(python.example_scipy_cobyla PROPERTIES
    TIMEOUT 300
    PASS_REGULAR_EXPRESSION "all 3 roll-outs are at the same points with the same F"
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1")
endif()

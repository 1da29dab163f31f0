# `import graspga`: the pybind11 module _graspga over the library, and the pure-Python
# package around it (python/graspga/*.py), assembled in build/python/graspga so that
# `PYTHONPATH=build/python python3 -c "import graspga"` works from the build tree, and
# installed by `cmake --install` into the system Python's dist-packages.
# PYTHON_EXECUTABLE (the system's Python) is chosen in apps/CMakeLists.txt.
# Debian: pybind11-dev (its FindPythonLibsNew needs python3-dev).
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "pybind11 not found: the Python module (import graspga, graspga batch) is not built; "
                  "install pybind11-dev and python3-dev (scripts/setup.sh does), or -DGRASPGA_PYTHON=OFF")
  return()
endif()

set(GRASPGA_PY_DIR ${CMAKE_BINARY_DIR}/python/graspga)
# NO_EXTRAS: no LTO (the libraries are not built with it; linking stays quick on 2 cores).
pybind11_add_module(_graspga MODULE NO_EXTRAS src/module.cpp)
target_link_libraries(_graspga PRIVATE graspga_pipeline)
set_target_properties(_graspga PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GRASPGA_PY_DIR})

file(GLOB GRASPGA_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/graspga/*.py)
foreach(src ${GRASPGA_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  configure_file(${src} ${GRASPGA_PY_DIR}/${name} COPYONLY)
endforeach()

set(GRASPGA_PYTHON_INSTALL_DIR "lib/python${PYTHON_VERSION_MAJOR}.${PYTHON_VERSION_MINOR}/dist-packages"
    CACHE STRING "where `cmake --install` puts the graspga package (relative to the prefix)")
install(TARGETS _graspga LIBRARY DESTINATION ${GRASPGA_PYTHON_INSTALL_DIR}/graspga)
install(FILES ${GRASPGA_PY_SOURCES} DESTINATION ${GRASPGA_PYTHON_INSTALL_DIR}/graspga)

if(GRASPGA_BUILD_TESTS)
  # pytest (Debian: python3-pytest), one ctest entry per file so that ctest -j runs them side by side.
  file(GLOB GRASPGA_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${GRASPGA_PY_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME Python.${name} COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Python.${name} PROPERTIES LABELS python TIMEOUT 900 SKIP_RETURN_CODE 77
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GRASPGA_BIN=${CMAKE_BINARY_DIR}/bin/graspga;GRASPGA_BUILD_DIR=${CMAKE_BINARY_DIR};GRASPGA_HAND_PATH=")
    # Timed side by side, and spawning worker processes: alone, not beside other tests.
    if(name STREQUAL "test_threads" OR name STREQUAL "test_batch")
      set_tests_properties(Python.${name} PROPERTIES RUN_SERIAL TRUE)
    endif()
  endforeach()
endif()

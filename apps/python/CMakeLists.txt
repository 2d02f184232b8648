# The Python module `shearbox` (docs/python.md): the extension _shearbox (pybind11) and the package
# around it, assembled in build/python/shearbox; tests by pytest (Debian's python3-pytest) under CTest.
# Debian's interpreter is the one with python3-numpy and python3-pytest (another, e.g. pyenv's, may come
# first on PATH); -DPython_EXECUTABLE=... chooses another one.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.11 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "the Python module needs Debian's pybind11-dev and python3-dev (bash scripts/setup.sh "
                      "installs them), or configure with -DSHEARBOX_PYTHON=OFF to build without it")
endif()

set(package_dir ${CMAKE_BINARY_DIR}/python/shearbox)
pybind11_add_module(_shearbox shearbox_module.cpp)
target_link_libraries(_shearbox PRIVATE dem_verification dem_runs dem_generated)
add_dependencies(_shearbox dem_version_header)
set_target_properties(_shearbox PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
configure_file(shearbox/__init__.py ${package_dir}/__init__.py COPYONLY)

add_test(NAME python.pytest
  COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
          --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest)
set_tests_properties(python.pytest PROPERTIES LABELS "python;medium" TIMEOUT 900
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SHEARBOX_SOURCE_DIR=${PROJECT_SOURCE_DIR};OMP_NUM_THREADS=1")

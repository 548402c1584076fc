# The Python module `cuspidal` (pybind11): the sub-commands of the command line run in the
# Python process, their JSON turned into dicts (apps/frontends/python/cuspidal/__init__.py). Built into
# build/python/cuspidal (PYTHONPATH=build/python) when pybind11 is installed (Debian
# pybind11-dev); scripts/setup.sh installs it.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter, whose headers pybind11 builds against (not a python3 of a user's PATH).
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for")
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "pybind11 not found: the Python module is not built")
  return()
endif()
set(CUSPIDAL_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/cuspidal)
pybind11_add_module(_cuspidal MODULE module.cpp)
target_link_libraries(_cuspidal PRIVATE cuspidal_cli)
target_compile_definitions(_cuspidal PRIVATE CUSPIDAL_VERSION="${PROJECT_VERSION}")
set_target_properties(_cuspidal PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CUSPIDAL_PYTHON_DIR})
# The pure-Python part next to the extension, refreshed at every build.
add_custom_command(OUTPUT ${CUSPIDAL_PYTHON_DIR}/__init__.py
                   COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/cuspidal/__init__.py
                           ${CUSPIDAL_PYTHON_DIR}/__init__.py
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cuspidal/__init__.py)
add_custom_target(cuspidal_python ALL DEPENDS ${CUSPIDAL_PYTHON_DIR}/__init__.py _cuspidal)
set(CUSPIDAL_HAVE_PYTHON_MODULE ON PARENT_SCOPE)
set(CUSPIDAL_PYTHON_EXECUTABLE ${PYTHON_EXECUTABLE} PARENT_SCOPE)

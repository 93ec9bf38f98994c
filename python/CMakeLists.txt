# The Python module `torq` (pybind11, Debian's pybind11-dev), built into build/python so that
# PYTHONPATH=build/python imports it, and its pytest tests (tests/python).

# Debian's pybind11, NumPy and pytest belong to Debian's interpreter; a python3 that comes
# first on the PATH (pyenv, a virtual environment) would lack them.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the torq module is built for")
endif()
find_package(Python 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(TORQ_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
file(GLOB TORQ_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The target is torq_python (`torq` is the C++ library); the file is torq.<abi>.so.
pybind11_add_module(torq_python ${TORQ_PYTHON_SOURCES})
set_target_properties(torq_python PROPERTIES OUTPUT_NAME torq LIBRARY_OUTPUT_DIRECTORY
                                                               ${TORQ_PYTHON_DIR})
target_link_libraries(torq_python PRIVATE torq_tasks torq_io torq_viewer torq_simulation)
# The type stubs beside the module, where type checkers and editors look. A rule of their
# own (not a step after linking), so that a change to the stubs alone is copied too.
add_custom_command(
  OUTPUT ${TORQ_PYTHON_DIR}/torq.pyi
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/torq.pyi ${TORQ_PYTHON_DIR}/torq.pyi
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/torq.pyi)
add_custom_target(torq_python_stubs ALL DEPENDS ${TORQ_PYTHON_DIR}/torq.pyi)
add_dependencies(torq_python torq_python_stubs)

# pytest through ctest, with the module of this build and the command line to compare with.
set(TORQ_PYTHON_TESTS_DIR ${CMAKE_SOURCE_DIR}/tests/python)
file(GLOB TORQ_PYTHON_TEST_FILES CONFIGURE_DEPENDS ${TORQ_PYTHON_TESTS_DIR}/test_*.py)
foreach(test_file ${TORQ_PYTHON_TEST_FILES})
  get_filename_component(test_name ${test_file} NAME_WE)
  add_test(NAME python.${test_name}
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file})
  set_tests_properties(python.${test_name} PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${TORQ_PYTHON_DIR};TORQ_CLI=$<TARGET_FILE:torq_cli>;TORQ_SOURCE_DIR=${CMAKE_SOURCE_DIR};TORQ_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()

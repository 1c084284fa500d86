# The Python module karc (karc_module.cpp: the bindings; convert.cpp: Python data to and from
# the library's types; plan.cpp: karc.plan; docs/python.md), built when pybind11 (pybind11-dev),
# Python's headers (python3-dev) and numpy (python3-numpy) are installed; skipped otherwise.
# Debian's interpreter comes first, being the one those packages are for, ahead of any other
# python3 on PATH (pyenv, a virtualenv); -DPython3_EXECUTABLE=... chooses another.
if(KARC_SANITIZE)
  # A sanitized module would need the sanitizer's runtime loaded before python3 itself.
  message(STATUS "karc: the Python module is not built with KARC_SANITIZE")
  return()
endif()
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 CONFIG QUIET)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE KARC_NO_NUMPY OUTPUT_QUIET
                  ERROR_QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND OR KARC_NO_NUMPY)
  message(STATUS "karc: the Python module is not built (it needs python3-dev, pybind11-dev and python3-numpy)")
  return()
endif()

pybind11_add_module(karc_python karc_module.cpp convert.cpp plan.cpp)
set_target_properties(karc_python PROPERTIES OUTPUT_NAME karc LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(karc_python PRIVATE karclib)
target_compile_options(karc_python PRIVATE -Wall -Wextra)
# Where Debian's python3 looks under a prefix (/usr/local/lib/python3.11/dist-packages).
set(KARC_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages
    CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
install(TARGETS karc_python LIBRARY DESTINATION ${KARC_PYTHON_INSTALL_DIR})

# tests/python over the module as built (ctest -L python); scripts/check-install.sh runs the
# same file over the installed copy.
if(KARC_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE KARC_NO_PYTEST OUTPUT_QUIET
                  ERROR_QUIET)
  if(KARC_NO_PYTEST)
    message(STATUS "karc: tests/python not registered (python3-pytest is not installed: scripts/install-deps.sh --test)")
  else()
    add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                 ${CMAKE_SOURCE_DIR}/tests/python)
    set_tests_properties(python PROPERTIES LABELS python TIMEOUT 900 ENVIRONMENT
                                           "PYTHONPATH=${CMAKE_BINARY_DIR}/python;KARC_BINARY=$<TARGET_FILE:karc>")
  endif()
endif()

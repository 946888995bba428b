# The Python module (python/, docs/python.md): built when GESIM_BUILD_PYTHON is on and pybind11,
# Python 3's headers and numpy are found, off with a message otherwise. Debian's interpreter
# (/usr/bin/python3, the one the Debian packages python3-numpy, python3-pytest and pybind11-dev
# serve) is preferred over another `python3` on PATH. Not in the sanitizer presets: an
# instrumented extension cannot load into an uninstrumented interpreter.
if(NOT GESIM_BUILD_PYTHON)
  return()
endif()
if(GESIM_SANITIZE OR GESIM_TSAN OR GESIM_FUZZ)
  message(STATUS "gesim: Python module off (a sanitizer build's extension cannot load into "
                 "the system's Python)")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(NOT Python3_FOUND)
  message(STATUS "gesim: Python module off (no Python 3 interpreter with its headers: "
                 "apt-get install python3-dev)")
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE gesim_numpy_rc
                OUTPUT_QUIET ERROR_QUIET)
if(NOT gesim_numpy_rc EQUAL 0)
  message(STATUS "gesim: Python module off (${Python3_EXECUTABLE} has no numpy: "
                 "apt-get install python3-numpy)")
  return()
endif()
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "gesim: Python module off (no pybind11: apt-get install pybind11-dev)")
  return()
endif()
message(STATUS "gesim: Python module on (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
add_subdirectory(python)

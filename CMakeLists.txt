cmake_minimum_required(VERSION 3.25)
project(gesim VERSION 0.1.0 DESCRIPTION "Kinematic simulator for multibody systems (Group Equations)"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GESIM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(GESIM_BUILD_TESTS "Build the test suite" ON)
option(GESIM_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(GESIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GESIM_BUILD_PYTHON "Build the Python module gesim (needs pybind11, Python 3 and numpy)" ON)

include(GNUInstallDirs)
include(cmake/GesimHelpers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # PNG charts (gesim::output)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)  # trajectory.h5 (gesim::output)
# MPI (Open MPI's libopenmpi-dev): design studies over the ranks of `mpirun -n K gesim ...`
# (src/gesim/distributed, docs/scaling.md). Optional: without it gesim runs on one machine.
option(GESIM_WITH_MPI "Build the MPI module gesim/distributed when MPI is found" ON)
set(GESIM_HAVE_MPI FALSE)
if(GESIM_WITH_MPI)
  # The C API from C++ (no MPI-2 C++ bindings: libmpi_cxx is neither linked nor needed).
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(GESIM_HAVE_MPI TRUE)
  else()
    message(STATUS "MPI not found: gesim is built without gesim/distributed (no design studies "
                   "over mpirun ranks); install libopenmpi-dev and openmpi-bin (scripts/bootstrap)")
  endif()
endif()
# Open MPI's components are dlopen'ed and closed before LeakSanitizer looks, so the memory they
# keep for the process's life shows as leaks from unknown modules, which no suppression can name:
# the tests that run gesim under mpirun (and their ranks, which inherit it) skip leak detection
# under ASan. Every other test still has it.
set(GESIM_MPI_TEST_ENVIRONMENT "")
if(GESIM_SANITIZE)
  set(GESIM_MPI_TEST_ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
if(GESIM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()
if(GESIM_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

add_subdirectory(src/gesim/core)
add_subdirectory(src/gesim/model)
add_subdirectory(src/gesim/linalg)
add_subdirectory(src/gesim/kinematics)
add_subdirectory(src/gesim/mechanisms)
add_subdirectory(src/gesim/output)
add_subdirectory(src/gesim/synthetic)
add_subdirectory(src/gesim/store)
add_subdirectory(src/gesim/exec)
add_subdirectory(src/gesim/tuning)
add_subdirectory(src/gesim/run)
if(GESIM_HAVE_MPI)
  add_subdirectory(src/gesim/distributed)
endif()
add_subdirectory(src/gesim/bench)
add_subdirectory(apps/gesim)
add_subdirectory(apps/studio)
add_subdirectory(fuzz)
if(GESIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
include(cmake/GesimPython.cmake)
if(GESIM_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# The installed package: gesim::gesim and the module targets, headers, gesim.pc.
include(cmake/GesimPackage.cmake)

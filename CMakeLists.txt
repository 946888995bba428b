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

include(GNUInstallDirs)
include(cmake/GesimHelpers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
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
add_subdirectory(apps/gesim)
add_subdirectory(apps/studio)
add_subdirectory(fuzz)
if(GESIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(GESIM_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# Exported targets: gesim::core, gesim::model, ...
install(EXPORT gesimTargets NAMESPACE gesim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gesim)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/gesimConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/gesimConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gesim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gesimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gesimConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/gesimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gesim)

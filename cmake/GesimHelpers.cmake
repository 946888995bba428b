# Helpers shared by every module's CMakeLists.txt.

# Compile options every gesim target gets.
add_library(gesim_options INTERFACE)
target_compile_options(gesim_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
# GCC 12 reports false -Wrestrict positives inside std::string's operator+ (GCC bug 105651).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(gesim_options INTERFACE -Wno-restrict)
endif()
if(GESIM_WARNINGS_AS_ERRORS)
  target_compile_options(gesim_options INTERFACE -Werror)
endif()
if(GESIM_SANITIZE)
  target_compile_options(gesim_options INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(gesim_options INTERFACE -fsanitize=address,undefined)
  # GCC 12 with the sanitizers at -O1 reports false -Wmaybe-uninitialized inside std::regex's
  # std::function members; the warning stays on in every build without them.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(gesim_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
# The `fuzz` preset (clang): coverage for libFuzzer and the sanitizers on every gesim target;
# fuzz/ links its targets with -fsanitize=fuzzer (docs/reliability.md, "Fuzzing").
option(GESIM_FUZZ "Build the libFuzzer targets of fuzz/ (clang only)" OFF)
if(GESIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GESIM_FUZZ needs clang (libFuzzer): configure with the fuzz preset")
  endif()
  target_compile_options(gesim_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(gesim_options INTERFACE -fsanitize=address,undefined)
endif()
# The `tsan` preset (clang, LLVM's libomp; docs/reliability.md, "ThreadSanitizer").
option(GESIM_TSAN "Build with ThreadSanitizer (clang with libomp)" OFF)
if(GESIM_TSAN)
  target_compile_options(gesim_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(gesim_options INTERFACE -fsanitize=thread)
endif()
install(TARGETS gesim_options EXPORT gesimTargets COMPONENT library)

# gesim_add_library(NAME SOURCES ... DEPS ...): library gesim_NAME exported as gesim::NAME.
function(gesim_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(gesim_${name} ${ARG_SOURCES})
  add_library(gesim::${name} ALIAS gesim_${name})
  set_target_properties(gesim_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME gesim_${name}
                                                 POSITION_INDEPENDENT_CODE ON)
  target_include_directories(gesim_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(gesim_${name} PUBLIC ${ARG_DEPS} PRIVATE gesim_options ${ARG_PRIVATE_DEPS})
  # The headers need C++20: a consumer of the installed package gets it from the target.
  target_compile_features(gesim_${name} PUBLIC cxx_std_20)
  # Everything the installed package holds is in the component "library" (the rest is in
  # cmake/GesimPackage.cmake), so that it installs without building the applications.
  install(TARGETS gesim_${name} EXPORT gesimTargets COMPONENT library)
  # The module's headers, as they are included: gesim/NAME/x.h. Headers only the tests use,
  # the CUDA backends' private ones (they include the toolkit's headers) and private headers
  # shared by the files of one concept (*_internal.h: they may name private dependencies'
  # types) are not installed.
  file(RELATIVE_PATH header_folder ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/${header_folder} COMPONENT library
          FILES_MATCHING PATTERN "*.h"
          PATTERN "testing" EXCLUDE PATTERN "tools" EXCLUDE PATTERN "*test*" EXCLUDE
          PATTERN "cuda_*.h" EXCLUDE PATTERN "*_internal.h" EXCLUDE
          PATTERN "allocation_counter.h" EXCLUDE)
  # The umbrella target gesim::gesim, the pkg-config file and the module graph check read this.
  set_property(GLOBAL APPEND PROPERTY GESIM_LIBRARIES gesim_${name})
endfunction()

# gesim_add_test(NAME SOURCES ... DEPS ... [LABELS ...] [ENVIRONMENT VAR=VALUE ...]): a GoogleTest
# executable under ctest.
function(gesim_add_test name)
  if(NOT GESIM_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} gesim_options GTest::gtest GTest::gtest_main)
  # Only the sources that read files of the tree get its absolute path: on every other object
  # the compile line stays the same in any checkout, so ccache shares them between checkouts.
  foreach(source IN LISTS ARG_SOURCES)
    get_filename_component(source_path ${source} ABSOLUTE)
    set(uses_source_dir "")
    if(EXISTS ${source_path})
      file(STRINGS ${source_path} uses_source_dir REGEX "GESIM_SOURCE_DIR" LIMIT_COUNT 1)
    endif()
    if(uses_source_dir)
      set_property(SOURCE ${source} TARGET_DIRECTORY ${name} APPEND PROPERTY COMPILE_DEFINITIONS
                   GESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
  endforeach()
  # A test is labelled "unit" unless it names its own label ("threads", "gpu", "display"), so
  # that `ctest -L threads` finds it (gtest_discover_tests passes one property value).
  set(labels unit)
  if(ARG_LABELS)
    set(labels ${ARG_LABELS})
  endif()
  set(properties LABELS "${labels}")
  if(ARG_ENVIRONMENT)
    list(APPEND properties ENVIRONMENT "${ARG_ENVIRONMENT}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
endfunction()

# gesim_add_benchmark(NAME SOURCES ... DEPS ...): a Google Benchmark executable (never a test).
function(gesim_add_benchmark name)
  if(NOT GESIM_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} gesim_options benchmark::benchmark
                                        benchmark::benchmark_main)
endfunction()

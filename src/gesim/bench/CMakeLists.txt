# The code `gesim bench` runs (docs/performance.md): the solver benchmark (`gesim bench solvers`:
# the best-library map, each backend against its library called directly, dense LU against
# BLIS's dgemm rate, E x I threads) and the autotuner-quality benchmark (`gesim bench tuning`).
# The Google Benchmark executables are in bench/ at the top.
#
# The dgemm rate and the E x I table call BLIS's typed API directly when linalg found BLIS's
# OpenMP build (the cached GESIM_BLIS_INCLUDE_DIR / GESIM_BLIS_LIBRARY; linalg then defines
# GESIM_HAVE_BLIS); without OpenMP the E x I table has one explicit thread.
find_package(OpenMP COMPONENTS CXX QUIET)

gesim_add_library(bench SOURCES solver_benchmark.cc tuning_benchmark.cc
                  DEPS gesim::tuning gesim::exec gesim::store gesim::synthetic gesim::linalg
                       gesim::model gesim::core)
if(OpenMP_CXX_FOUND)
  set_source_files_properties(solver_benchmark.cc PROPERTIES COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}")
  target_link_libraries(gesim_bench PRIVATE ${OpenMP_CXX_LIBRARIES})
endif()
if(GESIM_WITH_BLIS AND GESIM_BLIS_INCLUDE_DIR AND GESIM_BLIS_LIBRARY AND OpenMP_CXX_FOUND)
  target_include_directories(gesim_bench SYSTEM PRIVATE ${GESIM_BLIS_INCLUDE_DIR})
  target_link_libraries(gesim_bench PRIVATE ${GESIM_BLIS_LIBRARY})
endif()

gesim_add_test(bench_test SOURCES solver_benchmark_test.cc DEPS gesim::bench)

gesim_add_test(tuning_benchmark_test SOURCES tuning_benchmark_test.cc
               DEPS gesim::bench gesim::tuning gesim::mechanisms)
if(TARGET tuning_benchmark_test)
  target_compile_definitions(tuning_benchmark_test PRIVATE
                             GESIM_TUNING_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tuning_test_tmp")
endif()

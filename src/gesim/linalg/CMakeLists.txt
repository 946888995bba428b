# Linear algebra: one solver interface (linear_solver.h) and its backends.
#
# Each library backend has an option (ON by default) and is built when its library is found;
# otherwise it is not registered and the registry says why (gesim --version, gesim backends).
option(GESIM_WITH_KLU "Build the sparse-klu backend (SuiteSparse KLU)" ON)
option(GESIM_WITH_UMFPACK "Build the sparse-umfpack backend (SuiteSparse UMFPACK)" ON)
option(GESIM_WITH_LAPACK "Build the dense-lapack backend (LAPACK on the system BLAS)" ON)
option(GESIM_WITH_BLIS "Build the dense-blis backend (BLIS with OpenMP, nested threads)" ON)

set(linalg_sources sparsity_pattern.cc linear_solver.cc dense_lu.cc permutation_parity.cc
                   backend_registry.cc)
set(linalg_private_deps)
set(linalg_public_definitions)
set(linalg_private_definitions)
set(linalg_backend_tests)

find_path(GESIM_SUITESPARSE_INCLUDE_DIR SuiteSparse_config.h PATH_SUFFIXES suitesparse)
find_library(GESIM_SUITESPARSECONFIG_LIBRARY suitesparseconfig)

# gesim_linalg_suitesparse(VAR BACKEND HEADER LIBRARY PACKAGE): detects a SuiteSparse component.
macro(gesim_linalg_suitesparse var backend header library package)
  set(${var}_FOUND OFF)
  if(NOT GESIM_WITH_${var})
    list(APPEND linalg_private_definitions
         "GESIM_${var}_MISSING=\"disabled at build time (-DGESIM_WITH_${var}=OFF)\"")
  else()
    find_path(GESIM_${var}_INCLUDE_DIR ${header} PATH_SUFFIXES suitesparse)
    find_library(GESIM_${var}_LIBRARY ${library})
    if(GESIM_${var}_INCLUDE_DIR AND GESIM_${var}_LIBRARY AND GESIM_SUITESPARSECONFIG_LIBRARY)
      set(${var}_FOUND ON)
      list(APPEND linalg_public_definitions GESIM_HAVE_${var})
      list(APPEND linalg_private_deps ${GESIM_${var}_LIBRARY} ${GESIM_SUITESPARSECONFIG_LIBRARY})
      message(STATUS "gesim: ${backend} backend: ${GESIM_${var}_LIBRARY}")
    else()
      list(APPEND linalg_private_definitions
           "GESIM_${var}_MISSING=\"lib${library} or ${header} not found at build time (install ${package})\"")
      message(STATUS "gesim: ${backend} backend not built: lib${library} or ${header} not found")
    endif()
  endif()
endmacro()

gesim_linalg_suitesparse(KLU sparse-klu klu.h klu libsuitesparse-dev)
if(KLU_FOUND)
  list(APPEND linalg_sources klu_solver.cc)
  list(APPEND linalg_backend_tests klu_solver_test.cc)
endif()
gesim_linalg_suitesparse(UMFPACK sparse-umfpack umfpack.h umfpack libsuitesparse-dev)
if(UMFPACK_FOUND)
  list(APPEND linalg_sources umfpack_solver.cc)
  list(APPEND linalg_backend_tests umfpack_solver_test.cc)
endif()

set(LAPACK_FOUND OFF)
if(NOT GESIM_WITH_LAPACK)
  list(APPEND linalg_private_definitions
       "GESIM_LAPACK_MISSING=\"disabled at build time (-DGESIM_WITH_LAPACK=OFF)\"")
else()
  find_package(LAPACK QUIET)
  if(LAPACK_FOUND)
    list(APPEND linalg_sources lapack_lu.cc)
    list(APPEND linalg_backend_tests lapack_lu_test.cc)
    list(APPEND linalg_public_definitions GESIM_HAVE_LAPACK)
    # Plain library paths, not LAPACK::LAPACK: the installed export then needs no find_dependency.
    list(APPEND linalg_private_deps ${LAPACK_LIBRARIES} ${CMAKE_DL_LIBS})
    message(STATUS "gesim: dense-lapack backend: ${LAPACK_LIBRARIES}")
  else()
    list(APPEND linalg_private_definitions
         "GESIM_LAPACK_MISSING=\"LAPACK/BLAS not found at build time (install liblapack-dev libblas-dev)\"")
    message(STATUS "gesim: dense-lapack backend not built: LAPACK not found")
  endif()
endif()

# dense-blis: BLIS's OpenMP build (Debian: libblis-openmp-dev, header and library in a
# blis-openmp folder) and the compiler's OpenMP. Plain library paths, as for LAPACK.
find_package(OpenMP COMPONENTS CXX QUIET)
set(BLIS_FOUND OFF)
set(linalg_openmp_sources)
if(NOT GESIM_WITH_BLIS)
  list(APPEND linalg_private_definitions
       "GESIM_BLIS_MISSING=\"disabled at build time (-DGESIM_WITH_BLIS=OFF)\"")
else()
  find_path(GESIM_BLIS_INCLUDE_DIR blis.h
            HINTS /usr/include/${CMAKE_LIBRARY_ARCHITECTURE}/blis-openmp
            PATH_SUFFIXES blis-openmp blis)
  find_library(GESIM_BLIS_LIBRARY NAMES blis
               HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/blis-openmp
               PATH_SUFFIXES blis-openmp)
  if(GESIM_BLIS_INCLUDE_DIR AND GESIM_BLIS_LIBRARY AND OpenMP_CXX_FOUND)
    set(BLIS_FOUND ON)
    list(APPEND linalg_sources blis_lu.cc)
    list(APPEND linalg_openmp_sources blis_lu.cc)
    list(APPEND linalg_backend_tests blis_lu_test.cc)
    list(APPEND linalg_public_definitions GESIM_HAVE_BLIS)
    list(APPEND linalg_private_deps ${GESIM_BLIS_LIBRARY} ${OpenMP_CXX_LIBRARIES})
    message(STATUS "gesim: dense-blis backend: ${GESIM_BLIS_LIBRARY} (OpenMP ${OpenMP_CXX_VERSION})")
  else()
    list(APPEND linalg_private_definitions
         "GESIM_BLIS_MISSING=\"libblis, blis.h or OpenMP not found at build time (install libblis-openmp-dev)\"")
    message(STATUS "gesim: dense-blis backend not built: libblis, blis.h or OpenMP not found")
  endif()
endif()

# The solver benchmark (gesim bench solvers) times the libraries directly too; its E x I table
# needs OpenMP (without it the table has one explicit thread).
list(APPEND linalg_sources solver_benchmark.cc)
list(APPEND linalg_backend_tests solver_benchmark_test.cc)
if(OpenMP_CXX_FOUND)
  list(APPEND linalg_openmp_sources solver_benchmark.cc)
  list(APPEND linalg_private_deps ${OpenMP_CXX_LIBRARIES})
endif()

gesim_add_library(linalg SOURCES ${linalg_sources} DEPS gesim::core
                  PRIVATE_DEPS ${linalg_private_deps})
target_compile_definitions(gesim_linalg PUBLIC ${linalg_public_definitions}
                                        PRIVATE ${linalg_private_definitions})
if(KLU_FOUND OR UMFPACK_FOUND)
  target_include_directories(gesim_linalg SYSTEM PRIVATE ${GESIM_SUITESPARSE_INCLUDE_DIR})
endif()
if(BLIS_FOUND)
  target_include_directories(gesim_linalg SYSTEM PRIVATE ${GESIM_BLIS_INCLUDE_DIR})
endif()
if(linalg_openmp_sources)
  set_source_files_properties(${linalg_openmp_sources} PROPERTIES
                              COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}")
endif()

gesim_add_test(linalg_test SOURCES sparsity_pattern_test.cc linear_solver_test.cc dense_lu_test.cc
               permutation_parity_test.cc backend_registry_test.cc ${linalg_backend_tests}
               DEPS gesim::linalg Eigen3::Eigen)
gesim_add_test(linalg_conformance_test SOURCES backend_conformance_test.cc
               DEPS gesim::linalg Eigen3::Eigen)

# The proof that implicit threads run inside explicit threads (dense-blis only), labelled
# "threads" (about 10 s: BLIS opens a fresh nested OpenMP team in every call, see docs/linalg.md).
if(BLIS_FOUND)
  gesim_add_test(linalg_nested_threads_test SOURCES nested_threads_test.cc
                 DEPS gesim::linalg ${OpenMP_CXX_LIBRARIES} LABELS threads)
  target_compile_options(linalg_nested_threads_test PRIVATE ${OpenMP_CXX_FLAGS})
endif()

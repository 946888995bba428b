# Linear algebra: one solver interface (linear_solver.h) and its backends.
#
# Each library backend has an option (ON by default) and is built when its library is found;
# otherwise it is not registered and the registry says why (gesim --version, gesim backends).
option(GESIM_WITH_KLU "Build the sparse-klu backend (SuiteSparse KLU)" ON)
option(GESIM_WITH_UMFPACK "Build the sparse-umfpack backend (SuiteSparse UMFPACK)" ON)
option(GESIM_WITH_LAPACK "Build the dense-lapack backend (LAPACK on the system BLAS)" ON)
option(GESIM_WITH_BLIS "Build the dense-blis backend (BLIS with OpenMP, nested threads)" ON)
option(GESIM_WITH_MUMPS "Build the sparse-mumps backend (MUMPS, sequential build)" ON)
option(GESIM_WITH_CUDA
       "Build the gpu-dense, gpu-dense-host and gpu-batched backends (CUDA: cuSOLVER, cuBLAS)" ON)

set(linalg_sources sparsity_pattern.cc linear_solver.cc dense_lu.cc dense_qr.cc permutation_parity.cc
                   batched_lu.cc batched_lu_solver.cc backend_registry.cc direct_solve.cc
                   auto_solver.cc)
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

# sparse-mumps: MUMPS's sequential build (Debian: libmumps-seq-dev). Its fake MPI is inside
# libmumps_common_seq on Debian; other builds ship it as libmpiseq, linked when found.
set(MUMPS_FOUND OFF)
set(linalg_mumps_libraries)
if(NOT GESIM_WITH_MUMPS)
  list(APPEND linalg_private_definitions
       "GESIM_MUMPS_MISSING=\"disabled at build time (-DGESIM_WITH_MUMPS=OFF)\"")
else()
  find_path(GESIM_MUMPS_INCLUDE_DIR dmumps_c.h PATH_SUFFIXES mumps)
  find_library(GESIM_DMUMPS_LIBRARY NAMES dmumps_seq)
  find_library(GESIM_MUMPS_COMMON_LIBRARY NAMES mumps_common_seq)
  find_library(GESIM_MUMPS_MPISEQ_LIBRARY NAMES mpiseq_seq mpiseq)
  if(GESIM_MUMPS_INCLUDE_DIR AND GESIM_DMUMPS_LIBRARY AND GESIM_MUMPS_COMMON_LIBRARY)
    set(MUMPS_FOUND ON)
    set(linalg_mumps_libraries ${GESIM_DMUMPS_LIBRARY} ${GESIM_MUMPS_COMMON_LIBRARY})
    if(GESIM_MUMPS_MPISEQ_LIBRARY)
      list(APPEND linalg_mumps_libraries ${GESIM_MUMPS_MPISEQ_LIBRARY})
    endif()
    list(APPEND linalg_sources mumps_solver.cc)
    list(APPEND linalg_backend_tests mumps_solver_test.cc)
    list(APPEND linalg_public_definitions GESIM_HAVE_MUMPS)
    list(APPEND linalg_private_deps ${linalg_mumps_libraries})
    message(STATUS "gesim: sparse-mumps backend: ${GESIM_DMUMPS_LIBRARY}")
  else()
    list(APPEND linalg_private_definitions
         "GESIM_MUMPS_MISSING=\"libdmumps_seq, libmumps_common_seq or dmumps_c.h not found at build time (install libmumps-seq-dev)\"")
    message(STATUS "gesim: sparse-mumps backend not built: libdmumps_seq, libmumps_common_seq or dmumps_c.h not found")
  endif()
endif()

# gpu-dense, gpu-dense-host, gpu-batched: NVIDIA's CUDA toolkit (not a Debian package; found by
# FindCUDAToolkit, e.g. in /usr/local/cuda). Only the headers are used at build time: the
# libraries are opened with dlopen on first use (cuda_library.h says why), from the files found
# here and then by their bare names.
set(GESIM_CUDA_FOUND OFF)
set(linalg_cuda_sources cuda_library.cc cuda_device.cc cuda_dense_lu.cc cuda_batched_lu.cc)
if(NOT GESIM_WITH_CUDA)
  list(APPEND linalg_private_definitions
       "GESIM_CUDA_MISSING=\"disabled at build time (-DGESIM_WITH_CUDA=OFF)\"")
else()
  find_package(CUDAToolkit QUIET)
  if(CUDAToolkit_FOUND AND CUDA_cudart_LIBRARY AND CUDA_cusolver_LIBRARY AND CUDA_cublas_LIBRARY)
    set(GESIM_CUDA_FOUND ON)
    file(REAL_PATH "${CUDA_cudart_LIBRARY}" gesim_cudart_file)
    file(REAL_PATH "${CUDA_cusolver_LIBRARY}" gesim_cusolver_file)
    file(REAL_PATH "${CUDA_cublas_LIBRARY}" gesim_cublas_file)
    list(APPEND linalg_sources ${linalg_cuda_sources})
    list(APPEND linalg_backend_tests cuda_library_test.cc cuda_device_test.cc)
    list(APPEND linalg_public_definitions GESIM_HAVE_CUDA)
    list(APPEND linalg_private_deps ${CMAKE_DL_LIBS})
    set_source_files_properties(cuda_library.cc PROPERTIES COMPILE_DEFINITIONS
      "GESIM_CUDART_FILE=\"${gesim_cudart_file}\";GESIM_CUSOLVER_FILE=\"${gesim_cusolver_file}\";GESIM_CUBLAS_FILE=\"${gesim_cublas_file}\";GESIM_CUDA_TOOLKIT_VERSION=\"${CUDAToolkit_VERSION}\"")
    message(STATUS "gesim: gpu backends: CUDA ${CUDAToolkit_VERSION} (${gesim_cudart_file}, opened at run time)")
  else()
    list(APPEND linalg_private_definitions
         "GESIM_CUDA_MISSING=\"the CUDA toolkit (cuda_runtime_api.h, libcudart, libcusolver, libcublas) not found at build time (install NVIDIA's CUDA toolkit)\"")
    message(STATUS "gesim: gpu backends not built: CUDA toolkit not found")
  endif()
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
if(MUMPS_FOUND)
  target_include_directories(gesim_linalg SYSTEM PRIVATE ${GESIM_MUMPS_INCLUDE_DIR})
endif()
if(GESIM_CUDA_FOUND)
  target_include_directories(gesim_linalg SYSTEM PRIVATE ${CUDAToolkit_INCLUDE_DIRS})
endif()
if(linalg_openmp_sources)
  set_source_files_properties(${linalg_openmp_sources} PROPERTIES
                              COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}")
endif()

gesim_add_test(linalg_test SOURCES sparsity_pattern_test.cc linear_solver_test.cc dense_lu_test.cc
               dense_qr_test.cc permutation_parity_test.cc batched_lu_test.cc batched_lu_solver_test.cc
               backend_registry_test.cc direct_solve_test.cc auto_solver_test.cc
               ${linalg_backend_tests}
               DEPS gesim::linalg Eigen3::Eigen)
if(GESIM_CUDA_FOUND AND TARGET linalg_test)
  # cuda_library_test.cc checks the entry points against the headers.
  target_include_directories(linalg_test SYSTEM PRIVATE ${CUDAToolkit_INCLUDE_DIRS})
endif()
gesim_add_test(linalg_conformance_test SOURCES backend_conformance_test.cc
               DEPS gesim::linalg Eigen3::Eigen)

# The proof that implicit threads run inside explicit threads (dense-blis only), labelled
# "threads" (a few seconds of CPU per explicit thread, see docs/linalg.md).
if(BLIS_FOUND)
  gesim_add_test(linalg_nested_threads_test SOURCES nested_threads_test.cc
                 DEPS gesim::linalg ${OpenMP_CXX_LIBRARIES} LABELS threads)
  target_compile_options(linalg_nested_threads_test PRIVATE ${OpenMP_CXX_FLAGS})
endif()

# MUMPS's own allocations inside JOB = 2 and 3, and none of gesim's: its own binary, which
# replaces operator new and malloc to count them.
if(MUMPS_FOUND)
  gesim_add_test(linalg_mumps_allocation_test SOURCES mumps_solver_allocation_test.cc
                 DEPS gesim::linalg)
endif()

# The gpu backends on a device, labelled "gpu": on a machine without one every test is skipped
# with the reason (ctest -L gpu).
if(GESIM_CUDA_FOUND)
  gesim_add_test(linalg_gpu_test SOURCES cuda_dense_lu_test.cc cuda_batched_lu_test.cc
                 DEPS gesim::linalg Eigen3::Eigen LABELS gpu)
endif()

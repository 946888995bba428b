# The source paper's synthetic workloads: generated patterns and values, the basic routines of a
# group (factorise + solve on any backend, dense multiply and add), the DAG of a scenario, and
# the model `gesim new scenario` writes (docs/synthetic.md).
#
# Multiply and add use BLIS's typed API with a per-call rntm_t when linalg found BLIS's OpenMP
# build (the cached GESIM_BLIS_INCLUDE_DIR / GESIM_BLIS_LIBRARY), else Eigen on one thread.
find_package(OpenMP COMPONENTS CXX QUIET)

gesim_add_library(synthetic
                  SOURCES pattern.cc values.cc dense_routines.cc group_kernel.cc
                          synthetic_system.cc synthetic_run.cc scenario_model.cc
                  DEPS gesim::core gesim::model gesim::linalg
                  PRIVATE_DEPS Eigen3::Eigen)
if(OpenMP_CXX_FOUND)
  set_source_files_properties(dense_routines.cc PROPERTIES COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}")
  target_link_libraries(gesim_synthetic PRIVATE ${OpenMP_CXX_LIBRARIES})
endif()
if(GESIM_WITH_BLIS AND GESIM_BLIS_INCLUDE_DIR AND GESIM_BLIS_LIBRARY AND OpenMP_CXX_FOUND)
  target_compile_definitions(gesim_synthetic PRIVATE GESIM_SYNTHETIC_WITH_BLIS)
  target_include_directories(gesim_synthetic SYSTEM PRIVATE ${GESIM_BLIS_INCLUDE_DIR})
  target_link_libraries(gesim_synthetic PRIVATE ${GESIM_BLIS_LIBRARY})
  message(STATUS "gesim: synthetic multiply and add: BLIS ${GESIM_BLIS_LIBRARY}")
else()
  message(STATUS "gesim: synthetic multiply and add: Eigen, one thread (no BLIS with OpenMP)")
endif()

gesim_add_test(synthetic_test
               SOURCES counter_hash_test.cc pattern_test.cc values_test.cc dense_routines_test.cc
                       group_kernel_test.cc synthetic_system_test.cc synthetic_run_test.cc
                       scenario_model_test.cc
               DEPS gesim::synthetic gesim::linalg ${OpenMP_CXX_LIBRARIES})
if(OpenMP_CXX_FOUND)
  target_compile_options(synthetic_test PRIVATE ${OpenMP_CXX_FLAGS})
endif()
# Its own binary: gesim_allocation_counter replaces the global operator new.
gesim_add_test(synthetic_allocation_test SOURCES synthetic_allocation_test.cc
               DEPS gesim::synthetic gesim_allocation_counter)


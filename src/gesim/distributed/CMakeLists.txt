# Design studies, the normal and training sweeps and a synthetic scenario's levels over the
# ranks of an MPI job (docs/scaling.md). Configured only where find_package(MPI) found MPI for
# C++ (the top CMakeLists.txt); MPI stays private to the .cc files: no header here includes
# mpi.h.
gesim_add_library(distributed
                  SOURCES mpi_launch.cc mpi_session.cc study_row_message.cc distributed_study.cc
                          sweep_report_message.cc distributed_sweep.cc level_assignment.cc
                          level_cost_model.cc interconnect.cc distributed_levels.cc
                  DEPS gesim::run gesim::exec gesim::output gesim::core
                  PRIVATE_DEPS MPI::MPI_CXX nlohmann_json::nlohmann_json ${OpenMP_CXX_LIBRARIES})
# The step loop of distributed levels opens an OpenMP team per rank (plain library paths, as
# exec does, so the installed export needs no find_dependency(OpenMP)).
set_source_files_properties(distributed_levels.cc PROPERTIES COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}")

gesim_add_test(distributed_test
               SOURCES mpi_launch_test.cc mpi_session_test.cc study_row_message_test.cc
                       distributed_study_test.cc sweep_report_message_test.cc
                       distributed_sweep_test.cc level_assignment_test.cc
                       level_cost_model_test.cc interconnect_test.cc distributed_levels_test.cc
               DEPS gesim::distributed gesim::mechanisms MPI::MPI_CXX nlohmann_json::nlohmann_json
               ENVIRONMENT ${GESIM_MPI_TEST_ENVIRONMENT})
if(TARGET distributed_test)
  target_compile_definitions(distributed_test PRIVATE
                             GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/distributed_test_tmp"
                             GESIM_TUNING_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/distributed_test_tmp")
endif()

# Design studies and the normal and training sweeps over the ranks of an MPI job
# (docs/scaling.md). Configured only where find_package(MPI) found MPI for C++ (the top
# CMakeLists.txt); MPI stays private to the .cc files: no header here includes mpi.h.
gesim_add_library(distributed
                  SOURCES mpi_launch.cc mpi_session.cc study_row_message.cc distributed_study.cc
                          sweep_report_message.cc distributed_sweep.cc
                  DEPS gesim::run gesim::output gesim::core
                  PRIVATE_DEPS MPI::MPI_CXX)

gesim_add_test(distributed_test
               SOURCES mpi_launch_test.cc mpi_session_test.cc study_row_message_test.cc
                       distributed_study_test.cc sweep_report_message_test.cc
                       distributed_sweep_test.cc
               DEPS gesim::distributed gesim::mechanisms MPI::MPI_CXX
               ENVIRONMENT ${GESIM_MPI_TEST_ENVIRONMENT})
if(TARGET distributed_test)
  target_compile_definitions(distributed_test PRIVATE
                             GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/distributed_test_tmp"
                             GESIM_TUNING_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/distributed_test_tmp")
endif()

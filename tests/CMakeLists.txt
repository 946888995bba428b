# Integration tests: run the built gesim binary end to end, as a user would (docs/cli.md).
# Each test works in its own folder under the build tree (cli_test_tmp/).
gesim_add_test(cli_test SOURCES cli_test.cc DEPS gesim::model nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE GESIM_CLI="$<TARGET_FILE:gesim>"
                                            GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_test_tmp"
                                            GESIM_EXPECTED_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_test gesim)

# The limits a run meets (threads, memory, signals during the set-up, read-only databases).
gesim_add_test(cli_limits_test SOURCES cli_limits_test.cc)
target_compile_definitions(cli_limits_test PRIVATE GESIM_CLI="$<TARGET_FILE:gesim>"
                           GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_limits_test_tmp")
add_dependencies(cli_limits_test gesim)

# A mechanism's trajectory streamed while gesim run goes: constant memory, --every and
# --levels, an interrupted run and a full disk (gesim as a child process).
gesim_add_test(cli_stream_test SOURCES cli_stream_test.cc DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_stream_test PRIVATE GESIM_CLI="$<TARGET_FILE:gesim>"
                           GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_stream_test_tmp")
add_dependencies(cli_stream_test gesim)

# The example files in models/: coherent, solvable, equal to their generators.
gesim_add_test(example_models_test SOURCES example_models_test.cc
               DEPS gesim::kinematics gesim::mechanisms gesim::model)

# The example session of docs/tuning.md, run with the built binary (the page cannot rot).
gesim_add_test(tuning_doc_test SOURCES tuning_doc_test.cc)
target_compile_definitions(tuning_doc_test PRIVATE GESIM_CLI="$<TARGET_FILE:gesim>"
                           GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tuning_doc_test_tmp")
add_dependencies(tuning_doc_test gesim)

# Hostile input and hostile conditions (issue 16, docs/reliability.md): the reproducers of
# tests/data/hostile/ and generated ones, through the built binary.
gesim_add_test(hostile_input_test SOURCES hostile_input_test.cc DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(hostile_input_test PRIVATE
                           GESIM_CLI="$<TARGET_FILE:gesim>"
                           GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/hostile_input_test_tmp"
                           GESIM_HOSTILE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data/hostile")
add_dependencies(hostile_input_test gesim)

# The installed package: `cmake --install` into a fresh prefix, then tests/consumer built with
# find_package(gesim) and with pkg-config, run on a four-bar model (label "install").
set(gesim_consumer_launcher)
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(gesim_consumer_launcher -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
add_test(NAME install_test
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test_tmp
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DMODEL=${PROJECT_SOURCE_DIR}/models/four-bar.yaml
                 -DVERSION=${PROJECT_VERSION} -DCXX=${CMAKE_CXX_COMPILER}
                 -DGENERATOR=${CMAKE_GENERATOR} ${gesim_consumer_launcher}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/install_test.cmake)
set_tests_properties(install_test PROPERTIES LABELS install TIMEOUT 300)

# gesim sweep (docs/design-studies.md): closed forms, a direct run, the designs and threads.
gesim_add_test(cli_sweep_test SOURCES cli_sweep_test.cc)
target_compile_definitions(cli_sweep_test PRIVATE GESIM_CLI="$<TARGET_FILE:gesim>"
                           GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_sweep_test_tmp"
                           GESIM_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")
add_dependencies(cli_sweep_test gesim)
# The study's fixture model (gesim/run/study_testing.h, a header: nothing of the library is linked).
target_include_directories(cli_sweep_test PRIVATE ${PROJECT_SOURCE_DIR}/src)

# gesim run --distribute levels under `mpirun -n 3 --oversubscribe` (docs/scaling.md): label
# mpi; skipped with the reason where mpirun is absent.
if(TARGET gesim_distributed)
  gesim_add_test(cli_mpi_levels_test SOURCES cli_mpi_levels_test.cc LABELS mpi
                 DEPS nlohmann_json::nlohmann_json
                 ENVIRONMENT ${GESIM_MPI_TEST_ENVIRONMENT})
  target_compile_definitions(cli_mpi_levels_test PRIVATE GESIM_CLI="$<TARGET_FILE:gesim>"
                             GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_mpi_levels_test_tmp")
  add_dependencies(cli_mpi_levels_test gesim)
  target_include_directories(cli_mpi_levels_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
endif()

# gesim sweep under `mpirun -n 3 --oversubscribe` (docs/scaling.md): label mpi; skipped with the
# reason where mpirun is absent. Only where gesim was built with MPI (gesim/distributed).
if(TARGET gesim_distributed)
  gesim_add_test(cli_mpi_test SOURCES cli_mpi_test.cc LABELS mpi
                 DEPS gesim::tuning gesim::store  # reads the sweeps' databases
                 ENVIRONMENT ${GESIM_MPI_TEST_ENVIRONMENT})
  target_compile_definitions(cli_mpi_test PRIVATE GESIM_CLI="$<TARGET_FILE:gesim>"
                             GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_mpi_test_tmp")
  add_dependencies(cli_mpi_test gesim)
  target_include_directories(cli_mpi_test PRIVATE ${PROJECT_SOURCE_DIR}/src)
endif()

# gesim plot on a trajectory.h5 written with output::Hdf5TrajectoryWriter (docs/trajectory-files.md).
gesim_add_test(cli_trajectory_hdf5_test SOURCES cli_trajectory_hdf5_test.cc DEPS gesim::output)
target_compile_definitions(cli_trajectory_hdf5_test PRIVATE GESIM_CLI="$<TARGET_FILE:gesim>"
                           GESIM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_trajectory_hdf5_test_tmp")
add_dependencies(cli_trajectory_hdf5_test gesim)

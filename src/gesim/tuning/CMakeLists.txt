# The sweeps (normal, training, autotuning), the configuration space, the cost model, the
# autotuner and the database reports (docs/tuning.md).
find_package(OpenMP COMPONENTS CXX REQUIRED)

gesim_add_library(tuning
                  SOURCES configuration_space.cc cost_model.cc schedule_prediction.cc table.cc
                          report.cc runnable_model.cc run_record.cc machine_fingerprint.cc
                          normal_mode.cc routine_training.cc training_mode.cc step_overhead.cc
                          autotuner.cc
                  DEPS gesim::exec gesim::store gesim::output gesim::synthetic gesim::kinematics
                       gesim::linalg gesim::model gesim::core
                  PRIVATE_DEPS nlohmann_json::nlohmann_json ${OpenMP_CXX_LIBRARIES})
target_compile_definitions(gesim_tuning PRIVATE GESIM_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# Only the routine trainer opens parallel regions (E copies of a group at once).
set_source_files_properties(routine_training.cc PROPERTIES COMPILE_OPTIONS "${OpenMP_CXX_FLAGS}")

gesim_add_test(tuning_test
               SOURCES configuration_space_test.cc cost_model_test.cc schedule_prediction_test.cc
                       table_test.cc report_test.cc runnable_model_test.cc run_record_test.cc
                       machine_fingerprint_test.cc routine_training_test.cc step_overhead_test.cc
                       normal_mode_test.cc training_mode_test.cc autotuner_test.cc
               DEPS gesim::tuning gesim::mechanisms nlohmann_json::nlohmann_json)
if(TARGET tuning_test)
  target_compile_definitions(tuning_test PRIVATE
                             GESIM_TUNING_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tuning_test_tmp")
endif()

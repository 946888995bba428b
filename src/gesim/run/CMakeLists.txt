# A run of a model, above the tuning machinery: the mode names, the simple mode, the memory
# estimate, the full model check and the run facade both applications call (docs/architecture.md).
gesim_add_library(run
                  SOURCES mode.cc recorded_mechanism.cc simple_run.cc run_memory.cc
                          model_check_sequence.cc run.cc
                          settings_override.cc design_of_experiments.cc design_study.cc
                  DEPS gesim::tuning gesim::exec gesim::store gesim::output gesim::synthetic
                       gesim::kinematics gesim::model gesim::core
                  PRIVATE_DEPS nlohmann_json::nlohmann_json)

gesim_add_test(run_test
               SOURCES mode_test.cc simple_run_test.cc run_memory_test.cc
                       model_check_sequence_test.cc run_test.cc
                       settings_override_test.cc design_of_experiments_test.cc
                       design_study_test.cc
               DEPS gesim::run gesim::mechanisms nlohmann_json::nlohmann_json)
if(TARGET run_test)
  target_compile_definitions(run_test PRIVATE
                             GESIM_TUNING_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/run_test_tmp")
endif()

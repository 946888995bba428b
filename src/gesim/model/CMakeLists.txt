# The model document: file I/O (YAML, format v1), expressions, the structural coherence check.
# yaml-cpp stays private: no installed header of this module names a yaml-cpp type (the
# reader's model_reader_internal.h does, and is not installed).
gesim_add_library(model
  SOURCES model.cc expression.cc model_reader.cc model_reader_values.cc
          model_reader_mechanism.cc model_reader_scenario.cc model_reader_shared.cc
          model_writer.cc model_check.cc model_check_mechanism.cc model_check_groups.cc
          model_check_run_sections.cc structure_report.cc group_resolution.cc utf8.cc edit.cc
          mechanism_positions.cc replace_element.cc
  DEPS gesim::core
  PRIVATE_DEPS yaml-cpp)

gesim_add_test(model_test
  SOURCES model_test.cc expression_test.cc model_reader_test.cc model_reader_values_test.cc
          model_reader_mechanism_test.cc model_reader_scenario_test.cc
          model_reader_shared_test.cc model_writer_test.cc model_check_test.cc
          model_check_mechanism_test.cc model_check_groups_test.cc group_resolution_test.cc
          model_format_doc_test.cc utf8_test.cc edit_test.cc model_check_run_sections_test.cc
          structure_report_test.cc
          mechanism_positions_test.cc replace_element_test.cc
  DEPS gesim::model)

# The JSON Schema against the documented examples, with Debian's python3-jsonschema and
# python3-yaml (installed by scripts/bootstrap; the system interpreter, not a user's own).
if(GESIM_BUILD_TESTS)
  find_program(GESIM_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  add_test(NAME model_schema_test
           COMMAND ${GESIM_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/model_schema_test.py
                   ${PROJECT_SOURCE_DIR}/docs)
  set_tests_properties(model_schema_test PROPERTIES LABELS unit)
endif()

# Fuzz targets (docs/reliability.md, "Fuzzing"): the model file through check and one compiled
# step, and the expression parser.
#
# With GESIM_FUZZ (the `fuzz` preset, clang) each is a libFuzzer executable. Without it each is
# linked with replay_main.cc instead and runs once over its seed corpus under ctest, so that the
# targets compile in every build and the corpus (the example models, the reproducers of
# tests/data/hostile/) stays crash-free between fuzzing runs.
set(gesim_fuzz_model_corpus ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/tests/data/hostile)
set(gesim_fuzz_expression_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/expression)

# gesim_add_fuzzer(NAME SOURCE CORPUS dirs... DEPS ...)
function(gesim_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE" "CORPUS;DEPS" ${ARGN})
  if(GESIM_FUZZ)
    add_executable(${name} ${ARG_SOURCE})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${ARG_SOURCE} replay_main.cc)
  endif()
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} gesim_options)
  # The seed corpus folders, one a line, for scripts/fuzz and .ci/run.
  string(REPLACE ";" "\n" corpus_lines "${ARG_CORPUS}")
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}.corpus "${corpus_lines}\n")
  if(GESIM_BUILD_TESTS AND NOT GESIM_FUZZ)
    add_test(NAME ${name}_replay COMMAND ${name} ${ARG_CORPUS})
    set_tests_properties(${name}_replay PROPERTIES LABELS unit)
  endif()
endfunction()

gesim_add_fuzzer(model_fuzzer SOURCE model_fuzzer.cc CORPUS ${gesim_fuzz_model_corpus}
                 DEPS gesim::model gesim::kinematics)
gesim_add_fuzzer(expression_fuzzer SOURCE expression_fuzzer.cc
                 CORPUS ${gesim_fuzz_expression_corpus} DEPS gesim::model)

# The Python module `gesim` (docs/python.md): the extension gesim._gesim on pybind11 over the
# library's application layer, and the pure-Python package around it, laid out in
# BUILD/python/gesim so that PYTHONPATH=BUILD/python imports it.
set(GESIM_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR})

pybind11_add_module(_gesim MODULE NO_EXTRAS
                    src/module.cc src/errors.cc src/model.cc src/check.cc src/edit.cc
                    src/run.cc src/sweep.cc src/scenario.cc src/report.cc src/trajectory.cc)
target_link_libraries(_gesim PRIVATE gesim::output gesim::run gesim::mechanisms gesim::synthetic gesim::store
                                     gesim::tuning gesim::model gesim::core gesim_options)
set_target_properties(_gesim PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GESIM_PYTHON_DIR}/gesim
                                        CXX_VISIBILITY_PRESET hidden)

# The pure-Python layer and its stubs, copied beside the extension at build time.
set(gesim_python_files __init__.py errors.py _result.py __init__.pyi errors.pyi py.typed)
set(gesim_python_outputs)
foreach(f ${gesim_python_files})
  add_custom_command(OUTPUT ${GESIM_PYTHON_DIR}/gesim/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/gesim/${f}
                             ${GESIM_PYTHON_DIR}/gesim/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gesim/${f})
  list(APPEND gesim_python_outputs ${GESIM_PYTHON_DIR}/gesim/${f})
endforeach()
add_custom_target(gesim_python ALL DEPENDS ${gesim_python_outputs} _gesim)

if(GESIM_BUILD_TESTS)
  # pytest under ctest, one test per file: the module from this build, the CLI beside it for the
  # cross-checks.
  file(GLOB gesim_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${gesim_python_tests})
    get_filename_component(stem ${t} NAME_WE)
    add_test(NAME python_${stem}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python_${stem} PROPERTIES
                         LABELS python
                         ENVIRONMENT "PYTHONPATH=${GESIM_PYTHON_DIR};GESIM_CLI=$<TARGET_FILE:gesim>;GESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
                         TIMEOUT 600)
  endforeach()
endif()

# The overhead of model.run() over the C++ run (python/bench/run_overhead.py).
gesim_add_benchmark(run_overhead_benchmark SOURCES bench/run_overhead_benchmark.cc
                    DEPS gesim::run gesim::mechanisms gesim::model)

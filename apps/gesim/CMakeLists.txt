# gesim: the command-line tool (docs/cli.md). The binary lands in apps/gesim/gesim of the build
# tree.
add_executable(gesim main.cc args.cc settings_override.cc model_input.cc command_new.cc
                     command_check.cc command_decompose.cc command_run.cc command_plot.cc command_bench.cc
                     command_bench_tuning.cc command_backends.cc command_report.cc interrupt.cc
                     run_simple.cc run_sweeps.cc cli_messages.cc command_sweep.cc)
target_link_libraries(gesim PRIVATE gesim::bench gesim::run gesim::tuning gesim::exec gesim::store
                                    gesim::output gesim::mechanisms gesim::synthetic
                                    gesim::kinematics gesim::linalg gesim::model gesim::core nlohmann_json::nlohmann_json
                                    gesim_options)
target_compile_definitions(gesim PRIVATE GESIM_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
# Under mpirun: design studies over the ranks (gesim/distributed), where MPI was found.
if(TARGET gesim_distributed)
  target_link_libraries(gesim PRIVATE gesim::distributed)
  target_compile_definitions(gesim PRIVATE GESIM_HAVE_MPI=1)
endif()
install(TARGETS gesim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

gesim_add_test(cli_args_test SOURCES args_test.cc args.cc settings_override_test.cc
                                     settings_override.cc cli_messages_test.cc cli_messages.cc
               DEPS gesim::run gesim::bench gesim::output gesim::exec gesim::mechanisms gesim::kinematics gesim::linalg gesim::model gesim::core)
target_include_directories(cli_args_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
